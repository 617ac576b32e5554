//! Dynamics of five joints (RNEA, gravity, CRBA mass matrix, forward dynamics) on the
//! WidowX-250 of `../shared/robots` (the Lab-Volt estimate where it is absent), with FK of
//! the same chain as the in-run baseline.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lv5150_kin::urdf::{UrdfOptions, load_urdf};
use lv5150_kin::{Arm, Joints};

/// Deterministic states (splitmix64) in [-2, 2] per component.
fn states(n: usize) -> Vec<(Joints, Joints, Joints)> {
    let mut state: u64 = 0x5150_0d1a;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        4.0 * ((z ^ (z >> 31)) as f64 / u64::MAX as f64) - 2.0
    };
    (0..n)
        .map(|_| {
            let mut j = || Joints::from_fn(|_, _| next());
            (j(), j(), j())
        })
        .collect()
}

fn arm() -> Arm {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/robots/wx250/wx250.urdf"
    );
    load_urdf(path, &UrdfOptions::default()).map_or_else(|_| Arm::lab_volt_5150(), |m| m.arm)
}

fn bench(c: &mut Criterion) {
    let arm = arm();
    let Some(d) = arm.dynamics() else { return };
    let xs = states(1024);
    let mut g = c.benchmark_group("dynamics");
    let mut i = 0;
    g.bench_function("chain_fk_baseline", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            d.chain().fk(black_box(&xs[i].0))
        });
    });
    g.bench_function("rnea", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let (q, qd, qdd) = black_box(&xs[i]);
            d.inverse_dynamics(q, qd, qdd)
        });
    });
    g.bench_function("gravity", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            d.gravity_torques(black_box(&xs[i].0))
        });
    });
    g.bench_function("mass_matrix", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            d.mass_matrix(black_box(&xs[i].0))
        });
    });
    g.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            let (q, qd, tau) = black_box(&xs[i]);
            d.forward_dynamics(q, qd, tau)
        });
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
