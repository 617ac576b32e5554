//! One `Tracker::step` on the streams of a teleoperation loop, per robot: a smooth reachable
//! stream and a phone-like 6-D stream that leaves the workspace (figures in docs/teleop.md).

#[path = "common/streams.rs"]
mod streams;

use criterion::{Criterion, criterion_group, criterion_main};
use lv5150_kin::{Arm, Tracker, TrackerOptions};
use nalgebra::Isometry3;
use streams::{DT, phone, robots, smooth};

fn bench_stream(c: &mut Criterion, arm: &Arm, name: &str, stream: &[Isometry3<f64>]) {
    let Ok(mut tracker) = Tracker::new(arm, &arm.home(), TrackerOptions::for_arm(arm)) else {
        return;
    };
    let mut k = 0;
    c.bench_function(&format!("tracker_step/{}/{name}", arm.name()), |b| {
        b.iter(|| {
            k = (k + 1) % stream.len();
            if k == 0 {
                let _ = tracker.reset(arm, &arm.home());
            }
            tracker.step(arm, &stream[k], DT)
        });
    });
}

fn tracker(c: &mut Criterion) {
    for arm in robots() {
        let (_, reachable) = smooth(&arm, 3600, 0.35, 7);
        bench_stream(c, &arm, "smooth", &reachable);
        bench_stream(c, &arm, "phone", &phone(&arm, 3600, 1));
    }
}

criterion_group!(benches, tracker);
criterion_main!(benches);
