//! The few replacements that turn the markup an element shows into new markup, so that the page
//! parses only the parts of a figures panel that changed: moving the LQR's weight changes the LQR's
//! rows of the table, not the passive suspension's or the PID's.
//!
//! Markup is compared as trees of elements, to a depth: two lists of sibling elements of the same
//! length are compared element by element; an element that is the same is kept, one whose opening tag
//! is the same is compared inside, and any other is replaced whole. Where the lists differ in length,
//! or hold text between elements, or do not scan, the content of the element at that level (the
//! container's at the top) is replaced.
//!
//! [`apply`] is what the page does with the patches, on markup instead of nodes; the tests check that
//! it turns the old markup into the new exactly.

/// One replacement, at a path of element indices from the container (among element children only).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Patch<'a> {
    /// Replace the inner markup of the element at the path (the container itself if it is empty).
    Inner(Vec<usize>, &'a str),
    /// Replace the element at the path (never empty) with this markup.
    Outer(Vec<usize>, &'a str),
}

impl<'a> Patch<'a> {
    /// The path, the new markup, and whether it replaces the element itself (`Outer`).
    pub fn parts(&self) -> (&[usize], &'a str, bool) {
        match self {
            Patch::Inner(path, html) => (path, html, false),
            Patch::Outer(path, html) => (path, html, true),
        }
    }
}

/// Elements without content or closing tag in HTML. A tag that ends in `/>` is taken as closed too,
/// as it is in SVG (`<rect … />`).
const VOID: [&str; 14] = [
    "area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "param", "source",
    "track", "wbr",
];

/// One element of a list of siblings: its opening tag, its content and its whole markup.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Element<'a> {
    open: &'a str,
    inner: &'a str,
    whole: &'a str,
}

/// The end of the tag that starts at `from` (just past its `>`), and whether it closes itself
/// (`<br>`, `<rect … />`).
fn tag_end(s: &str, from: usize) -> Option<(usize, bool)> {
    // The first `>` outside a quoted attribute value.
    let mut quote = None;
    let close = s[from..].find(|c: char| {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, '>') => return true,
            _ => {}
        }
        false
    })?;
    let end = from + close + 1;
    let tag = &s[from + 1..end - 1];
    let name_len = tag
        .find(|c: char| c.is_ascii_whitespace() || c == '/')
        .unwrap_or(tag.len());
    let name = &tag[..name_len];
    if !name.starts_with(|c: char| c.is_ascii_alphabetic())
        || !name.bytes().all(|b| b.is_ascii_alphanumeric())
    {
        return None;
    }
    Some((end, tag.ends_with('/') || VOID.contains(&name)))
}

/// The sibling elements `s` consists of; `None` if there is text between them (or around them) or the
/// markup does not scan.
fn elements(s: &str) -> Option<Vec<Element<'_>>> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        if !s[i..].starts_with('<') || s[i..].starts_with("</") {
            return None;
        }
        let (open_end, closed) = tag_end(s, i)?;
        // The matching closing tag (its start and end; none for an element that closes itself):
        // count the elements opened and closed in between.
        let (mut depth, mut k) = (1usize, open_end);
        let close = if closed {
            (open_end, open_end)
        } else {
            loop {
                let p = k + s[k..].find('<')?;
                if s[p..].starts_with("</") {
                    let q = p + s[p..].find('>')? + 1;
                    depth -= 1;
                    if depth == 0 {
                        break (p, q);
                    }
                    k = q;
                } else {
                    let (q, closed) = tag_end(s, p)?;
                    depth += usize::from(!closed);
                    k = q;
                }
            }
        };
        out.push(Element {
            open: &s[i..open_end],
            inner: &s[open_end..close.0],
            whole: &s[i..close.1],
        });
        i = close.1;
    }
    Some(out)
}

/// The patches that turn `old` (what the container holds) into `new`, comparing `depth` levels of
/// elements (0: replace the container's content whenever it differs).
pub fn patches<'a>(old: &str, new: &'a str, depth: usize) -> Vec<Patch<'a>> {
    let mut out = Vec::new();
    diff(old, new, depth, &mut Vec::new(), &mut out);
    out
}

fn diff<'a>(
    old: &str,
    new: &'a str,
    depth: usize,
    path: &mut Vec<usize>,
    out: &mut Vec<Patch<'a>>,
) {
    if old == new {
        return;
    }
    let lists = (depth > 0)
        .then(|| elements(old).zip(elements(new)))
        .flatten()
        .filter(|(a, b)| a.len() == b.len());
    let Some((a, b)) = lists else {
        out.push(Patch::Inner(path.clone(), new));
        return;
    };
    for (i, (a, b)) in a.iter().zip(&b).enumerate() {
        if a.whole == b.whole {
            continue;
        }
        path.push(i);
        if a.open == b.open && a.whole != a.open {
            diff(a.inner, b.inner, depth - 1, path, out);
        } else {
            out.push(Patch::Outer(path.clone(), b.whole));
        }
        path.pop();
    }
}

/// Whether applying `patches` (to reach `new`) is likely cheaper than replacing the whole content:
/// each patch is a few calls into the browser to find its element, then a parse, so many patches, or
/// patches that parse most of the markup anyway, lose to one parse of it all.
pub fn worth_patching(patches: &[Patch<'_>], new: &str) -> bool {
    let replaced: usize = patches.iter().map(|p| p.parts().1.len()).sum();
    patches.len() <= MAX_PATCHES && replaced * 2 <= new.len()
}

/// The most patches [`worth_patching`] takes.
pub const MAX_PATCHES: usize = 12;

/// `patches` applied to markup: what the container holds after them. `None` if a path leads nowhere.
pub fn apply(old: &str, patches: &[Patch<'_>]) -> Option<String> {
    let mut html = old.to_string();
    for p in patches {
        let (path, new, outer) = p.parts();
        // The byte range of the content (or the element) at the path.
        let (mut from, mut to) = (0, html.len());
        for (level, &i) in path.iter().enumerate() {
            let e = *elements(&html[from..to])?.get(i)?;
            let start = from + (e.whole.as_ptr() as usize - html[from..].as_ptr() as usize);
            if outer && level + 1 == path.len() {
                (from, to) = (start, start + e.whole.len());
            } else {
                let inner = start + e.open.len();
                (from, to) = (inner, inner + e.inner.len());
            }
        }
        html.replace_range(from..to, new);
    }
    Some(html)
}
