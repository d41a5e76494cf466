use hisrl_envs::physics::*;
use hisrl_envs::roads::*;
use hisrl_envs::metrics::MetricsAccumulator;
fn main() {
    for name in hisrl_envs::presets::suspension_names() {
        let cfg = hisrl_envs::presets::suspension(name).unwrap();
        let m = HalfCarModel::new(&cfg).unwrap();
        for mode in [PhysicsMode::Nonlinear, PhysicsMode::Linear] {
        let mut sim = Simulator::new(m.clone(), mode, StepSettings::default()).unwrap();
        println!("{name} {mode:?} n={} stiff={:.0} substeps={}", m.layout().len(), sim.stiffness_bound(), sim.substeps());
        if mode == PhysicsMode::Nonlinear { for md in m.modes() { println!("   {:.3} Hz z={:.3} {}", md.freq_hz, md.damping_ratio, md.label); } }
        let mut road = EventRoad { events: vec![RoadEvent { start: 15.0, shape: EventShape::HalfSine{height:0.1,length:1.0}, track: Track::Right }]};
        let mut acc = MetricsAccumulator::default();
        let t0 = std::time::Instant::now();
        let c0 = m.circuit_contents(sim.state());
        let mut pmin = f64::MAX;
        for _ in 0..800 { let s = sim.step(&Inputs::default(), &mut road, 15.0).unwrap().clone(); let x = sim.state(); acc.push([x[0],x[1],x[2],x[3]], &s, 0.005); for p in &s.pressure { pmin = pmin.min(*p);} }
        let el = t0.elapsed().as_secs_f64();
        let c1 = m.circuit_contents(sim.state());
        println!("  {:.0} steps/s  {:?}", 800.0/el, acc.finish());
        println!("  contents {:?} -> {:?} pmin {pmin}", c0, c1);
        }
    }
}
