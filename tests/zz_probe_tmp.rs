use sprung::*;
use std::time::Instant;
#[test]
fn probe() {
    let s = Scenario::default();
    let a = Analysis::run(&s).unwrap();
    let g = freq::FreqGrid::default();
    let t = Instant::now(); let mut x = 0.0;
    for _ in 0..100 { x += freq::from_analysis(&a, &g).unwrap().f_hz[3]; }
    println!("freq from_analysis: {:?} per call", t.elapsed()/100);
    let t = Instant::now();
    for _ in 0..20 { x += freq::response(&s, &g).unwrap().f_hz[3]; }
    println!("freq response (with LQR design): {:?} per call", t.elapsed()/20);
    let t = Instant::now();
    for _ in 0..5 { x += sweep::from_analysis(&a, &sweep::SweepGrid::default()).unwrap().mass_error[3]; }
    println!("sweep from_analysis: {:?} per call", t.elapsed()/5);
    let mut si = s.clone(); si.road.kind = scenario::RoadKind::Iso8608;
    let t = Instant::now();
    for _ in 0..10 { x += road::samples(&si)[100]; }
    println!("iso road samples 5001: {:?}", t.elapsed()/10);
    let mut e = Engine::default(); e.update(&s).unwrap();
    let mut s2 = s.clone(); s2.pid.body.kp *= 1.1;
    let t = Instant::now();
    for i in 0..50 { s2.pid.body.kp *= 1.0 + 1e-3*(i as f64); x += e.update(&s2).unwrap().t[1]; }
    println!("engine pid update: {:?}", t.elapsed()/50);
    let t = Instant::now();
    for _ in 0..50 { x += comfort::WkFilter::new(0.001).unwrap().dt(); }
    println!("wk discretise: {:?}", t.elapsed()/50);
    println!("{x}");
}
