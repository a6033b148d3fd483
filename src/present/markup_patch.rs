//! The few changes that turn the markup an element shows into new markup, so that the page parses
//! only what it must of a figures panel: moving the LQR's weight changes the LQR's figures and a few
//! attributes of the table, not the passive suspension's or the PID's, and not the table's structure.
//!
//! Markup is compared as trees of nodes (elements and text), to a depth: two lists of sibling nodes of
//! the same length and kinds are compared node by node. A text that differs is set as text; an element
//! that is the same is kept; one whose opening tag is the same, or differs only in the values of its
//! attributes, has those attributes set and is compared inside; any other (an attribute added or
//! removed, say) is replaced whole. Where the lists differ in length or kinds, or do not scan, or a
//! text that differs holds a character reference, the content of the element at that level (the
//! container's at the top) is replaced. Setting an attribute or a text costs the page a few
//! microseconds, a parse about fifty ([`worth_patching`]).
//!
//! [`apply`] is what the page does with the patches, on markup instead of nodes; the tests check that
//! it turns the old markup into the new exactly.
//!
//! The page's DOM after the patches is what parsing the new markup gives for the markup the crate
//! writes, a subset of HTML that a test holds every panel to (`tests/markup_patch.rs`): attribute
//! values in double quotes, each name once and in the case the parser keeps; a table's rows inside
//! its `<thead>` or `<tbody>`; `/>` only in SVG; no `\r`, and no `<pre>`, `<textarea>`, `<script>` or
//! `<style>`, whose text the parser reads otherwise. Outside it a patch may set what a parse would
//! not (or a path may lead nowhere, and then the page sets the whole panel).

/// One change, at a path of element indices from the container (among element children only).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Patch<'a> {
    /// Replace the inner markup of the element at the path (the container itself if it is empty).
    Inner(Vec<usize>, &'a str),
    /// Replace the element at the path (never empty) with this markup.
    Outer(Vec<usize>, &'a str),
    /// Set the attribute named so of the element at the path (never empty) to this value, which is
    /// [`plain`] (the markup's, without its quotes).
    Attribute(Vec<usize>, &'a str, &'a str),
    /// Set child node `k` (elements and texts counted) of the element at the path, a text, to this
    /// text, which is [`plain`].
    Text(Vec<usize>, usize, &'a str),
}

impl<'a> Patch<'a> {
    /// The path of the element the patch changes.
    pub fn path(&self) -> &[usize] {
        match self {
            Patch::Inner(path, _)
            | Patch::Outer(path, _)
            | Patch::Attribute(path, _, _)
            | Patch::Text(path, _, _) => path,
        }
    }

    /// The markup the page parses for the patch (none for an attribute or a text).
    pub fn parsed(&self) -> &'a str {
        match self {
            Patch::Inner(_, html) | Patch::Outer(_, html) => html,
            Patch::Attribute(..) | Patch::Text(..) => "",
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
    // The first `>` outside a quoted attribute value, by bytes: the three characters sought are ASCII,
    // and no other character's UTF-8 holds their bytes.
    let bytes = s.as_bytes();
    let mut k = from;
    let close = loop {
        let p = k + bytes
            .get(k..)?
            .iter()
            .position(|&b| b == b'>' || b == b'"' || b == b'\'')?;
        match bytes[p] {
            b'>' => break p,
            // A quoted value: on past the same quote.
            quote => k = next(s, p + 1, quote)? + 1,
        }
    };
    // By bytes too: the name ends at an ASCII space or `/`, and is ASCII letters and digits.
    let tag = &bytes[from + 1..close];
    let name_len = tag
        .iter()
        .position(|&b| b.is_ascii_whitespace() || b == b'/')
        .unwrap_or(tag.len());
    let name = &tag[..name_len];
    if !name.first().is_some_and(u8::is_ascii_alphabetic)
        || !name.iter().all(u8::is_ascii_alphanumeric)
    {
        return None;
    }
    let void = VOID.iter().any(|v| v.as_bytes() == name);
    Some((close + 1, tag.ends_with(b"/") || void))
}

/// One node of a list of siblings: an element, or the text between two elements (never empty).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Node<'a> {
    Element(Element<'a>),
    Text(&'a str),
}

/// Where the tags and elements of some markup end, found in one pass: for the `<` of each opening
/// tag, at its byte offset, the offsets of the tag's end and of the `</` that closes the element
/// (0 for one that closes itself). Comparing markup level by level reads these, rather than
/// scanning each element's content again at every level (a third of a panel's time in the page).
struct Ends<'a> {
    markup: &'a str,
    /// By byte offset: (the opening tag's end, its element's closing tag's start, or 0 if it closes
    /// itself); (0, 0) elsewhere.
    at: Vec<(u32, u32)>,
}

impl<'a> Ends<'a> {
    /// `None` if the markup does not scan: a tag that does not end or is no tag, a closing tag
    /// without an element to close, or an element left open; and for markup of 4 GiB or more.
    /// (Below that, a list of sibling nodes scans, in [`nodes`], exactly where its markup does.)
    fn of(markup: &'a str) -> Option<Ends<'a>> {
        if markup.len() >= u32::MAX as usize {
            return None;
        }
        let mut at = vec![(0, 0); markup.len()];
        // One more than the offset of the innermost element open (0 for none). Until it closes, an
        // element's second value holds this for the element around it.
        let mut open: usize = 0;
        let mut k = 0;
        while let Some(p) = next(markup, k, b'<') {
            if markup.as_bytes().get(p + 1) == Some(&b'/') {
                let o = open.checked_sub(1)?;
                open = at[o].1 as usize;
                at[o].1 = p as u32;
                k = next(markup, p, b'>')? + 1;
            } else {
                let (q, closed) = tag_end(markup, p)?;
                at[p].0 = q as u32;
                if !closed {
                    at[p].1 = open as u32;
                    open = p + 1;
                }
                k = q;
            }
        }
        (open == 0).then_some(Ends { markup, at })
    }

    /// The sibling nodes `s` (a part of the markup that starts at a node) consists of; `None` for
    /// a string that is no part of it.
    fn nodes(&self, s: &'a str) -> Option<Vec<Node<'a>>> {
        let base = (s.as_ptr() as usize).wrapping_sub(self.markup.as_ptr() as usize);
        let mut out = Vec::new();
        let mut i = 0;
        while i < s.len() {
            if s.as_bytes()[i] != b'<' {
                let end = next(s, i, b'<').unwrap_or(s.len());
                out.push(Node::Text(&s[i..end]));
                i = end;
                continue;
            }
            // The opening tag's end (none at a closing tag), and the start and end of the tag
            // that closes the element (the opening tag's end for one that closes itself).
            let (open_end, close) = *self.at.get(base.wrapping_add(i))?;
            let open_end = (open_end as usize).checked_sub(base).filter(|&e| e > i)?;
            let (close, end) = match close as usize {
                0 => (open_end, open_end),
                c => (c - base, next(self.markup, c, b'>')? + 1 - base),
            };
            out.push(Node::Element(Element {
                open: &s[i..open_end],
                inner: &s[open_end..close],
                whole: &s[i..end],
            }));
            i = end;
        }
        Some(out)
    }
}

/// The offset of the first byte `b` (ASCII) in `s` from offset `from` on.
fn next(s: &str, from: usize, b: u8) -> Option<usize> {
    Some(from + s.as_bytes().get(from..)?.iter().position(|&c| c == b)?)
}

/// The sibling nodes `s` consists of; `None` if the markup does not scan.
fn nodes(s: &str) -> Option<Vec<Node<'_>>> {
    Ends::of(s)?.nodes(s)
}

/// The `i`-th element among `s`'s sibling nodes.
fn element_at(s: &str, i: usize) -> Option<Element<'_>> {
    nodes(s)?
        .into_iter()
        .filter_map(|n| match n {
            Node::Element(e) => Some(e),
            Node::Text(_) => None,
        })
        .nth(i)
}

/// The attribute values that differ between opening tags `old` and `new` (the new ones), if the
/// tags differ in nothing else: split at their double quotes, the pieces outside the quotes (the
/// tag's and the attributes' names) are the same, and hold no single quote. `None` too if a value
/// that differs is not [`plain`], or no ` name=` comes before it.
fn attribute_changes<'a>(old: &str, new: &'a str) -> Option<Vec<(&'a str, &'a str)>> {
    let (mut a, mut b) = (Some(old), Some(new));
    let mut changes = Vec::new();
    // The last piece outside the quotes: ` name=` before a value.
    let mut before = "";
    let mut outside = true;
    loop {
        match (piece(&mut a), piece(&mut b)) {
            // Pieces outside and inside the quotes alternate, so an odd count closes every quote.
            (None, None) => return (!outside).then_some(changes),
            (Some(x), Some(y)) if outside => {
                if x != y || x.contains('\'') {
                    return None;
                }
                before = y;
            }
            (Some(x), Some(y)) => {
                if x != y {
                    // The name: the bytes after the last space, before the `=` that ends the piece.
                    let bytes = before.as_bytes();
                    let end = before.len().checked_sub(1).filter(|&e| bytes[e] == b'=')?;
                    let space = bytes[..end].iter().rposition(|&c| c == b' ')?;
                    // (A piece that is no name makes the page's `setAttribute` fail, and the page
                    // then sets the whole panel.)
                    if space + 1 == end || !plain(y) {
                        return None;
                    }
                    changes.push((&before[space + 1..end], y));
                }
            }
            _ => return None,
        }
        outside = !outside;
    }
}

/// The next piece of `rest` up to a double quote (all of it if none), taken from it.
fn piece<'a>(rest: &mut Option<&'a str>) -> Option<&'a str> {
    let s = rest.take()?;
    Some(match s.split_once('"') {
        Some((p, r)) => {
            *rest = Some(r);
            p
        }
        None => s,
    })
}

/// Whether text or an attribute value reads in the page as the markup holds it: it has no character
/// reference (`&`), the one thing the HTML parser would change.
pub fn plain(raw: &str) -> bool {
    !raw.contains('&')
}

/// How many levels the page compares a figures panel to ([`patches`]): the panel's blocks, their rows
/// and cells (the table's, a row of figures' spans) and what these hold, down to the texts and the
/// cost bars' SVG rectangles.
pub const PANEL_DEPTH: usize = 6;

/// The patches that turn `old` (what the container holds) into `new`, comparing `depth` levels of
/// elements (0: replace the container's content whenever it differs).
pub fn patches<'a>(old: &'a str, new: &'a str, depth: usize) -> Vec<Patch<'a>> {
    let mut out = Vec::new();
    // Markup that does not scan has its container's content replaced (in `diff`, its nodes are
    // none).
    let ends = Ends::of(old).zip(Ends::of(new));
    diff(ends.as_ref(), old, new, depth, &mut Vec::new(), &mut out);
    out
}

/// The ends of the old and the new markup, if both scan.
type Both<'e, 'a> = Option<&'e (Ends<'a>, Ends<'a>)>;

fn diff<'a>(
    ends: Both<'_, 'a>,
    old: &'a str,
    new: &'a str,
    depth: usize,
    path: &mut Vec<usize>,
    out: &mut Vec<Patch<'a>>,
) {
    if old == new {
        return;
    }
    // Two lists of the same kinds of node, each text that differs plain: else (found on the way, so
    // what was pushed for this level is taken back) the content is replaced.
    let start = out.len();
    let lists = ends
        .filter(|_| depth > 0)
        .and_then(|(a, b)| a.nodes(old).zip(b.nodes(new)));
    let same = match lists {
        Some((a, b)) if a.len() == b.len() => {
            let mut element = 0;
            a.iter().zip(&b).enumerate().all(|(k, pair)| match pair {
                (Node::Text(x), Node::Text(y)) => {
                    if x != y {
                        out.push(Patch::Text(here(path), k, y));
                    }
                    x == y || plain(y)
                }
                (Node::Element(x), Node::Element(y)) => {
                    if x.whole != y.whole {
                        path.push(element);
                        diff_element(ends, x, y, depth, path, out);
                        path.pop();
                    }
                    element += 1;
                    true
                }
                _ => false,
            })
        }
        _ => false,
    };
    if !same {
        out.truncate(start);
        out.push(Patch::Inner(here(path), new));
    }
}

/// A patch's own copy of the path (one function for the four kinds: the page's wasm is smaller so).
#[inline(never)]
fn here(path: &[usize]) -> Vec<usize> {
    path.to_vec()
}

/// The patches that turn element `x` into `y` (at `path`, which ends with the element's index).
fn diff_element<'a>(
    ends: Both<'_, 'a>,
    x: &Element<'a>,
    y: &Element<'a>,
    depth: usize,
    path: &mut Vec<usize>,
    out: &mut Vec<Patch<'a>>,
) {
    let changes = if x.open == y.open {
        Some(Vec::new())
    } else {
        attribute_changes(x.open, y.open)
    };
    // The closing tags too (`</b>` against `</i>`, or one that closes itself against one that
    // does not): the opening tags alone do not tell.
    fn close<'e>(e: &Element<'e>) -> &'e str {
        &e.whole[e.open.len() + e.inner.len()..]
    }
    match changes {
        Some(changes) if close(x) == close(y) => {
            for (name, value) in changes {
                out.push(Patch::Attribute(here(path), name, value));
            }
            diff(ends, x.inner, y.inner, depth - 1, path, out);
        }
        _ => out.push(Patch::Outer(here(path), y.whole)),
    }
}

/// What a patch costs the page, in twelfths of a microsecond: a parse about 50 µs and 1 µs per twelve
/// bytes, an attribute 2 µs, a text 1 µs, each step to the element a sixth (headless Chromium, from
/// the page's wasm and in a script: a parse is most of a panel's time).
fn cost(p: &Patch<'_>) -> usize {
    let walk: usize = p.path().iter().map(|i| 2 * (i + 1)).sum();
    walk + match p {
        Patch::Inner(_, html) | Patch::Outer(_, html) => parse_cost(html),
        Patch::Attribute(..) => 24,
        Patch::Text(..) => 12,
    }
}

fn parse_cost(html: &str) -> usize {
    600 + html.len()
}

/// Whether applying `patches` (to reach `new`) is likely cheaper than replacing the whole content
/// (one parse of `new`): many patches, or patches that parse most of the markup anyway, lose to it.
pub fn worth_patching(patches: &[Patch<'_>], new: &str) -> bool {
    patches.iter().map(cost).sum::<usize>() < parse_cost(new)
}

/// `patches` for the page's one call that applies them (`sprungPatch` in `www/patch.js`): a list of
/// numbers and the patches' strings end to end. Per patch: its kind (0 [`Patch::Inner`], 1
/// [`Patch::Outer`], 2 [`Patch::Attribute`], 3 [`Patch::Text`]), its path's length and indices, a
/// text's node index, then the length of each of its strings (the markup; or the attribute's name and
/// value; or the text) in UTF-16 units, as JavaScript slices them. Through the wasm boundary each DOM
/// call costs about as much again as the call itself, and each string is decoded apart.
pub fn encode(patches: &[Patch<'_>]) -> (Vec<u32>, String) {
    let (mut ops, mut text) = (Vec::new(), String::new());
    for p in patches {
        let (kind, strings): (u32, [&str; 2]) = match p {
            Patch::Inner(_, html) => (0, [html, ""]),
            Patch::Outer(_, html) => (1, [html, ""]),
            Patch::Attribute(_, name, value) => (2, [name, value]),
            Patch::Text(_, _, t) => (3, [t, ""]),
        };
        ops.push(kind);
        ops.push(p.path().len() as u32);
        ops.extend(p.path().iter().map(|&i| i as u32));
        if let Patch::Text(_, k, _) = p {
            ops.push(*k as u32);
        }
        for s in &strings[..1 + usize::from(kind == 2)] {
            ops.push(s.encode_utf16().count() as u32);
            text.push_str(s);
        }
    }
    (ops, text)
}

/// `patches` applied to markup: what the container holds after them. `None` if a path leads nowhere
/// (or a text patch to a node that is not a text).
pub fn apply(old: &str, patches: &[Patch<'_>]) -> Option<String> {
    let mut html = old.to_string();
    for p in patches {
        // The byte range of the element's content at the path (the container's if it is empty),
        // and of its opening tag and whole markup.
        let (mut from, mut to) = (0, html.len());
        let mut element = None;
        for &i in p.path() {
            let e = element_at(&html[from..to], i)?;
            let start = e.whole.as_ptr() as usize - html.as_ptr() as usize;
            element = Some((start, e.open.len(), e.whole.len()));
            from = start + e.open.len();
            to = from + e.inner.len();
        }
        match (p, element) {
            (Patch::Inner(_, new), _) => html.replace_range(from..to, new),
            (Patch::Outer(_, new), Some((start, _, len))) => {
                html.replace_range(start..start + len, new)
            }
            (Patch::Attribute(_, name, value), Some((start, open, _))) => {
                // The value after the first piece outside the quotes that ends in ` name=` (as
                // `attribute_changes` reads the tag; a value may hold ` name="` itself).
                let tag = &html[start..start + open];
                let mut at = 0;
                let mut pieces = tag.split('"');
                loop {
                    let outside = pieces.next()?;
                    let inside = pieces.next()?;
                    at += outside.len() + 1;
                    if outside.ends_with(&format!(" {name}=")) {
                        let from = start + at;
                        html.replace_range(from..from + inside.len(), value);
                        break;
                    }
                    at += inside.len() + 1;
                }
            }
            (Patch::Text(_, k, text), _) => {
                let node = *nodes(&html[from..to])?.get(*k)?;
                let Node::Text(t) = node else {
                    return None;
                };
                let start = t.as_ptr() as usize - html.as_ptr() as usize;
                html.replace_range(start..start + t.len(), text);
            }
            _ => return None,
        }
    }
    Some(html)
}
