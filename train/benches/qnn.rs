//! Quaternion network speed: the frozen policy per action vs burn's batch-1 forward of the
//! same 16 → 64 → 64 → 4 network, burn's batched forward + backward per sample, and the two
//! Hamilton weight constructions (`cat` vs one selection matmul) in a training step.
use burn::tensor::{Device, Tensor, TensorData};
use criterion::{criterion_group, criterion_main, Criterion};
use hisrl_envs::controller::{Controller, PlantView};
use hisrl_envs::policy::QnnPolicy;
use hisrl_train::quaternion::{
    hamilton_weight, hamilton_weight_cat, selection_matrix, QuaternionMlpConfig,
};

fn qnn(c: &mut Criterion) {
    let cpu = Device::flex();
    let mlp = QuaternionMlpConfig::new(16, vec![64, 64], 4).init(&cpu);
    let mut frozen = QnnPolicy::from_file(mlp.to_policy_file("bench", "0", 4), "bench");
    let obs: Vec<f32> = (0..16).map(|i| (i as f32 * 0.37).sin()).collect();
    let mut action = [0.0f32; 4];
    let plant = PlantView {
        state: &[],
        road: hisrl_envs::corners::PerCorner::default(),
    };
    c.bench_function("frozen_policy_action_16_64_64_4", |b| {
        b.iter(|| frozen.act(std::hint::black_box(&obs), &plant, &mut action))
    });
    c.bench_function("burn_forward_batch1_16_64_64_4", |b| {
        b.iter(|| {
            let x = Tensor::<2>::from_data(TensorData::new(obs.clone(), [1, 16]), &cpu);
            mlp.forward(x).into_data()
        })
    });
    let ad = Device::flex().autodiff();
    let mlp_ad = QuaternionMlpConfig::new(16, vec![64, 64], 4).init(&ad);
    let batch = 256;
    let xs: Vec<f32> = (0..batch * 16).map(|i| (i as f32 * 0.11).sin()).collect();
    c.bench_function("burn_forward_backward_batch256", |b| {
        b.iter(|| {
            let x = Tensor::<2>::from_data(TensorData::new(xs.clone(), [batch, 16]), &ad);
            mlp_ad.forward(x).powi_scalar(2).sum().backward()
        })
    });
    let (ni, no) = (16, 16);
    let comp = |s: f32| {
        let v: Vec<f32> = (0..ni * no).map(|i| (i as f32 * s).sin()).collect();
        Tensor::<2>::from_data(TensorData::new(v, [ni, no]), &ad).require_grad()
    };
    let (r, i, j, k) = (comp(0.1), comp(0.2), comp(0.3), comp(0.4));
    let x = Tensor::<2>::from_data(
        TensorData::new(vec![0.1f32; batch * 4 * ni], [batch, 4 * ni]),
        &ad,
    );
    let sel = selection_matrix(&ad);
    c.bench_function("weight_matmul_train_step_64x64_batch256", |b| {
        b.iter(|| {
            let w = hamilton_weight(r.clone(), i.clone(), j.clone(), k.clone(), sel.clone());
            x.clone().matmul(w).tanh().sum().backward()
        })
    });
    c.bench_function("weight_cat_train_step_64x64_batch256", |b| {
        b.iter(|| {
            let w = hamilton_weight_cat(r.clone(), i.clone(), j.clone(), k.clone());
            x.clone().matmul(w).tanh().sum().backward()
        })
    });
    let real = Tensor::<2>::from_data(TensorData::new(vec![0.01f32; 64 * 64], [64, 64]), &ad)
        .require_grad();
    c.bench_function("real_dense_train_step_64x64_batch256", |b| {
        b.iter(|| x.clone().matmul(real.clone()).tanh().sum().backward())
    });
}

criterion_group!(benches, qnn);
criterion_main!(benches);
