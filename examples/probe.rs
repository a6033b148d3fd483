use sprung::*;
fn main() {
    let a = Analysis::run(&Scenario::default()).unwrap();
    println!("K {:?} res {:e}", a.lqr.k, a.lqr.relative_residual);
    for s in Suspension::ALL {
        let pz = &a.get(s).pole_zero;
        println!("{} {:?}", s.key(), pz.stability);
        for p in &pz.poles {
            println!("  pole {:.12} {:.12}", p.re, p.im);
        }
        for o in Output::PAPER {
            println!(
                "  zeros {}: {:?}",
                o.key(),
                pz.zeros_of(o)
                    .iter()
                    .map(|z| (z.re, z.im, z.cancels_pole))
                    .collect::<Vec<_>>()
            );
        }
    }
}
