//! The quaternion layer tests of `docs/learning.md`, and parity of the burn network with the frozen
//! plain-Rust policy.
use burn::module::Module;
use burn::tensor::{Device, Tensor, TensorData};
use hisrl_envs::controller::{Controller, PlantView};
use hisrl_envs::policy::{hamilton_matrix, LayerFile, PolicyFile, QnnPolicy};
use hisrl_train::quaternion::{
    hamilton_weight, hamilton_weight_cat, selection_matrix, QuaternionLinear, QuaternionMlp,
    QuaternionMlpConfig,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn device() -> Device {
    Device::flex()
}

fn tensor2(v: Vec<f32>, shape: [usize; 2], device: &Device) -> Tensor<2> {
    Tensor::from_data(TensorData::new(v, shape), device)
}

fn values(t: Tensor<2>) -> Vec<f32> {
    t.into_data().try_into_vec::<f32>().unwrap()
}

fn random(rng: &mut ChaCha8Rng, n: usize) -> Vec<f32> {
    (0..n).map(|_| rng.random_range(-1.0..1.0)).collect()
}

/// A 4 → 4 layer with one quaternion weight.
fn single(w: [f32; 4], device: &Device) -> QuaternionLinear {
    let mut f = PolicyFile::zeros("", "", 4, 4, &[]);
    let l = &mut f.layers[0];
    (l.r, l.i, l.j, l.k) = (
        vec![vec![w[0]]],
        vec![vec![w[1]]],
        vec![vec![w[2]]],
        vec![vec![w[3]]],
    );
    QuaternionLinear::from_layer_file(l, device)
}

fn hamilton(w: [f32; 4], x: [f32; 4]) -> [f32; 4] {
    let ([a, b, c, d], [e, f, g, h]) = (w, x);
    [
        a * e - b * f - c * g - d * h,
        a * f + b * e + c * h - d * g,
        a * g - b * h + c * e + d * f,
        a * h + b * g - c * f + d * e,
    ]
}

#[test]
fn a_one_to_one_layer_is_the_hamilton_product_identity_and_i() {
    let d = device();
    let x = [0.5, 0.4, -0.3, 0.2];
    for w in [
        [0.3, -0.2, 0.1, 0.25],
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
    ] {
        let y = values(single(w, &d).forward(tensor2(x.to_vec(), [1, 4], &d)));
        let h = hamilton(w, x);
        for c in 0..4 {
            // f32 sums of four products: 1e-6
            assert!((y[c] - h[c]).abs() < 1e-6, "w {w:?}: {y:?} vs {h:?}");
        }
        let norm = |q: &[f32]| q.iter().map(|v| v * v).sum::<f32>().sqrt();
        assert!((norm(&y) - norm(&w) * norm(&x)).abs() < 1e-6);
    }
}

#[test]
fn the_single_matmul_weight_equals_the_cat_weight_exactly() {
    let d = device();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let (ni, no) = (5, 7);
    let c: Vec<Tensor<2>> = (0..4)
        .map(|_| tensor2(random(&mut rng, ni * no), [ni, no], &d))
        .collect();
    let a = values(hamilton_weight(
        c[0].clone(),
        c[1].clone(),
        c[2].clone(),
        c[3].clone(),
        selection_matrix(&d),
    ));
    let b = values(hamilton_weight_cat(
        c[0].clone(),
        c[1].clone(),
        c[2].clone(),
        c[3].clone(),
    ));
    assert_eq!(a.len(), 16 * ni * no);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x, y, "±1 × one component plus zeros is exact");
    }
    // the ONNX export's real matrix of the same components is the trainer's, bit for bit
    let rows = |t: &Tensor<2>| values(t.clone()).chunks(no).map(<[f32]>::to_vec).collect();
    let layer = LayerFile {
        d_input: 4 * ni,
        d_output: 4 * no,
        r: rows(&c[0]),
        i: rows(&c[1]),
        j: rows(&c[2]),
        k: rows(&c[3]),
        bias: vec![0.0; 4 * no],
    };
    assert_eq!(hamilton_matrix(&layer), b);
}

#[test]
fn initial_weights_have_e_modulus_squared_four_sigma_squared_and_zero_bias() {
    let cfg = QuaternionMlpConfig::new(256, vec![], 256).with_seed(9);
    let l = &cfg.init(&device()).to_policy_file("", "", 256).layers[0];
    let mut sum = 0.0f64;
    for a in 0..64 {
        for o in 0..64 {
            let q = [l.r[a][o], l.i[a][o], l.j[a][o], l.k[a][o]];
            sum += q.iter().map(|v| f64::from(*v).powi(2)).sum::<f64>();
        }
    }
    let sigma2 = 1.0 / (2.0 * 128.0);
    // 4 096 χ²₄ draws: relative standard error 1.1 %; 5 % is four of them
    assert!((sum / 4096.0 / (4.0 * sigma2) - 1.0).abs() < 0.05);
    assert!(l.bias.iter().all(|b| *b == 0.0));
    // the same config gives the same bits; the output gain scales the last layer only
    let again = cfg.init(&device()).to_policy_file("", "", 256);
    assert_eq!(&again.layers[0], l);
    let two = QuaternionMlpConfig::new(8, vec![8], 4).with_seed(3);
    let (one, small) = (
        two.init(&device()).to_layers(),
        two.clone()
            .with_output_gain(0.01)
            .init(&device())
            .to_layers(),
    );
    assert_eq!(one[0], small[0]);
    assert!((small[1].r[0][0] - 0.01 * one[1].r[0][0]).abs() < 1e-9);
}

#[test]
fn parameter_count_is_in_out_over_four_plus_out() {
    let d = device();
    let mlp = QuaternionMlpConfig::new(16, vec![64, 64], 4).init(&d);
    assert_eq!(
        mlp.parameter_count(),
        16 * 64 / 4 + 64 + 64 * 64 / 4 + 64 + 64 * 4 / 4 + 4
    );
}

#[test]
fn burn_and_frozen_forward_agree_to_1e_5_on_random_inputs() {
    let d = device();
    for (obs, hidden, act, seed) in [
        (12, vec![16], 2, 1),
        (16, vec![64, 64], 4, 2),
        (20, vec![32, 8], 2, 3),
    ] {
        let cfg = QuaternionMlpConfig::new(obs, hidden.clone(), act).with_seed(seed);
        let mlp = cfg.init(&d);
        let file = mlp.to_policy_file("test", "0", act);
        let mut frozen = QnnPolicy::from_file(file, "test");
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x = random(&mut rng, 1000 * obs);
        let y = values(mlp.forward(tensor2(x.clone(), [1000, obs], &d)));
        let width = y.len() / 1000;
        let mut worst: f32 = 0.0;
        let mut action = vec![0.0; act];
        for n in 0..1000 {
            frozen.act(
                &x[n * obs..(n + 1) * obs],
                &PlantView {
                    state: &[],
                    road: hisrl_envs::corners::PerCorner::default(),
                },
                &mut action,
            );
            for (a, yb) in action.iter().zip(&y[n * width..n * width + act]) {
                worst = worst.max((a - yb).abs());
            }
        }
        assert!(worst <= 1e-5, "{obs} {hidden:?} {act}: worst {worst}");
    }
}

#[test]
fn autodiff_gradients_match_finite_differences() {
    let d = Device::flex().autodiff();
    let mlp = QuaternionMlpConfig::new(8, vec![8], 4)
        .with_seed(5)
        .init(&d);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let xv = random(&mut rng, 3 * 8);
    let x = tensor2(xv.clone(), [3, 8], &d);
    let loss = |m: &QuaternionMlp| m.forward(x.clone()).powi_scalar(2).sum();
    let grads = loss(&mlp).backward();
    let g: Vec<f32> = mlp.layers[0]
        .j
        .grad(&grads)
        .unwrap()
        .into_data()
        .try_into_vec::<f32>()
        .unwrap();
    let base = mlp.to_policy_file("", "", 4);
    for (a, o) in [(0usize, 0usize), (1, 1)] {
        let value = |delta: f32| {
            let mut f = base.clone();
            f.layers[0].j[a][o] += delta;
            let m = QuaternionMlp::from_policy_file(&f, &Device::flex());
            let xs = tensor2(xv.clone(), [3, 8], &Device::flex());
            values(m.forward(xs).powi_scalar(2).sum().reshape([1, 1]))[0]
        };
        let h = 1e-2;
        let fd = (value(h) - value(-h)) / (2.0 * h);
        let ad = g[a * 2 + o];
        // f32 central difference at h = 1e-2: truncation ~h² f''' and rounding ~1e-7/h
        assert!(
            (fd - ad).abs() < 2e-3 + 1e-2 * ad.abs(),
            "j[{a}][{o}]: fd {fd} vs ad {ad}"
        );
    }
}

#[test]
fn save_and_load_round_trip_the_weights() {
    let d = device();
    let cfg = QuaternionMlpConfig::new(12, vec![16], 2).with_seed(7);
    let mlp = cfg.init(&d);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("qnn.bpk");
    mlp.clone().save_file(&path).unwrap();
    let zero = QuaternionMlpConfig::new(12, vec![16], 2)
        .with_seed(99)
        .init(&d);
    let loaded = zero.try_load_file(&path).unwrap();
    assert_eq!(
        loaded.to_policy_file("", "", 2),
        mlp.to_policy_file("", "", 2)
    );
    // a corrupt file is an error, not a panic
    std::fs::write(&path, b"not a burnpack").unwrap();
    assert!(cfg.init(&d).try_load_file(&path).is_err());
}
