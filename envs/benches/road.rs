//! ISO 8608 road generation: cost per metre of profile and per 5 ms control step at 15 m/s
//! (one contact sample pair per RK4 stage at ~5 sub-steps, plus a preview look-ahead).
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hisrl_envs::roads::{Iso8608Config, Iso8608Road, Road};

fn road(c: &mut Criterion) {
    let mut group = c.benchmark_group("iso8608");
    let cfg = Iso8608Config::default();
    let mut gen = Iso8608Road::new(cfg.clone()).unwrap();
    let mut x = 0.0;
    group.throughput(Throughput::Elements(1));
    group.bench_function("per_metre", |b| {
        b.iter(|| {
            x += 1.0;
            gen.sample(x)
        })
    });
    let mut gen = Iso8608Road::new(cfg).unwrap();
    let mut x = 0.0;
    let (v, dt) = (15.0, 0.005);
    group.bench_function("per_control_step_15_m_s", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for k in 0..16 {
                acc += gen.sample(x + v * dt * k as f64 / 16.0).height[0];
            }
            acc += gen.sample(x + 5.0).height[1];
            x += v * dt;
            acc
        })
    });
    group.finish();
}

criterion_group!(benches, road);
criterion_main!(benches);
