//! Collision checks: distances against hand computations, margins, obstacles, the table, and
//! IK that steps past a colliding solution to the next-nearest free one.

use lv5150_kin::{
    Arm, CandidateStatus, CollisionModel, IkError, IkOptions, Joints, LinkShape, Obstacle, PairSet,
    Shape, joints_from_deg,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn sphere_on(link: &str, frame: usize, at: Vector3<f64>, radius: f64) -> LinkShape {
    LinkShape {
        link: link.into(),
        frame,
        frame_from_shape: Isometry3::from_parts(Translation3::from(at), UnitQuaternion::identity()),
        shape: Shape::Sphere { radius },
    }
}

fn ball(name: &str, at: Vector3<f64>, radius: f64) -> Obstacle {
    Obstacle {
        name: name.into(),
        root_from_shape: Isometry3::from_parts(Translation3::from(at), UnitQuaternion::identity()),
        shape: Shape::Sphere { radius },
    }
}

/// Spheres on the Lab-Volt's frames: base, shoulder, elbow, wrist, gripper and tool point.
fn sphere_arm() -> (Arm, Vec<LinkShape>) {
    let arm = Arm::lab_volt_5150();
    let shapes = vec![
        sphere_on("base", 0, Vector3::new(0.0, 0.0, 0.12), 0.10),
        sphere_on("shoulder", 1, Vector3::zeros(), 0.05),
        sphere_on("elbow", 2, Vector3::zeros(), 0.04),
        sphere_on("wrist", 3, Vector3::zeros(), 0.035),
        sphere_on("gripper", 5, Vector3::new(0.0, 0.0, -0.04), 0.03),
    ];
    (arm, shapes)
}

#[test]
fn distances_match_hand_computation() {
    let (arm, shapes) = sphere_arm();
    let mut model = CollisionModel::new(&arm, &shapes, true).unwrap();
    // Check only what this test computes by hand: the gripper against the table.
    model
        .set_pairs(PairSet {
            links: vec![],
            table: vec![4],
        })
        .unwrap();
    let home = arm.home();
    let tool = arm.fk(&home).translation.vector;
    // Gripper sphere centre: 40 mm back up the approach (which points down at home).
    let centre = tool + Vector3::new(0.0, 0.0, 0.04);
    let report = model.check(&arm, &home);
    assert!(!report.is_colliding());
    assert!(
        (report.min_distance - (centre.z - 0.03)).abs() < 1e-9,
        "{report:?}"
    );
    assert_eq!(report.closest, Some(("gripper".into(), "table".into())));

    // An obstacle 100 mm beside the gripper sphere: 100 − 30 − 25 = 45 mm.
    model
        .add_obstacle(&ball("ball", centre + Vector3::new(0.0, 0.1, 0.0), 0.025))
        .unwrap();
    let report = model.check(&arm, &home);
    assert!((report.min_distance - 0.045).abs() < 1e-9, "{report:?}");
    assert_eq!(report.closest, Some(("gripper".into(), "ball".into())));
    assert!((model.clearance(&arm, &home) - 0.045).abs() < 1e-9);
    assert!(!model.collides(&arm, &home));

    // A margin of 50 mm makes it collide; moving the ball into the gripper does too.
    let wide = model.clone().with_margin(0.05).unwrap();
    let report = wide.check(&arm, &home);
    assert_eq!(report.colliding.len(), 1);
    assert_eq!(
        (
            report.colliding[0].a.as_str(),
            report.colliding[0].b.as_str()
        ),
        ("gripper", "ball")
    );
    model
        .add_obstacle(&ball("ball", centre + Vector3::new(0.0, 0.04, 0.0), 0.025))
        .unwrap();
    let report = model.check(&arm, &home);
    assert!(report.is_colliding() && report.colliding[0].distance == 0.0);
    assert!(model.remove_obstacle("ball"));
    assert!(!model.check(&arm, &home).is_colliding());
}

#[test]
fn the_gripper_into_the_table_collides() {
    let (arm, shapes) = sphere_arm();
    let model = CollisionModel::new(&arm, &shapes, true).unwrap();
    // Upper arm level, forearm straight down, gripper down: the tool point is 50 mm below
    // the table top.
    let q = joints_from_deg([0.0, 0.0, -90.0, 90.0, 0.0]);
    assert!(arm.fk(&q).translation.vector.z < -0.04);
    let report = model.check(&arm, &q);
    assert!(
        report
            .colliding
            .iter()
            .any(|p| p.a == "gripper" && p.b == "table"),
        "{report:?}"
    );
    // The pair search kept the gripper against the table and dropped the base, which always
    // stands on it.
    let names = model.link_names();
    assert!(model.pairs().table.iter().any(|&i| names[i] == "gripper"));
    assert!(!model.pairs().table.iter().any(|&i| names[i] == "base"));
    // Adjacent links are never paired.
    for &(i, j) in &model.pairs().links {
        assert!(!(names[i] == "elbow" && names[j] == "wrist"));
    }
}

#[test]
fn bad_shapes_and_obstacles_are_refused() {
    let (arm, mut shapes) = sphere_arm();
    shapes.push(LinkShape {
        shape: Shape::Sphere { radius: f64::NAN },
        ..shapes[0].clone()
    });
    assert!(CollisionModel::new(&arm, &shapes, true).is_err());
    let (arm, shapes) = sphere_arm();
    let mut model = CollisionModel::new(&arm, &shapes, true).unwrap();
    assert!(
        model
            .add_obstacle(&ball("table", Vector3::zeros(), 0.1))
            .is_err()
    );
    assert!(
        model
            .add_obstacle(&ball("b", Vector3::new(f64::INFINITY, 0.0, 0.0), 0.1))
            .is_err()
    );
    let flat = Obstacle {
        name: "flat".into(),
        root_from_shape: Isometry3::identity(),
        shape: Shape::ConvexHull {
            points: vec![
                Point3::origin(),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(1.0, 1.0, 0.0),
            ],
        },
    };
    assert!(model.add_obstacle(&flat).is_err());
    assert!(model.clone().with_margin(-1.0).is_err());
    assert!(
        model
            .set_pairs(PairSet {
                links: vec![(0, 99)],
                table: vec![]
            })
            .is_err()
    );
}

#[test]
fn ik_steps_past_a_colliding_solution_to_the_next_nearest_free_one() {
    // Unlimited joints, so that both elbow branches are feasible.
    let free = (0..5).fold(Arm::lab_volt_5150(), |a, j| {
        a.with_limits(j, -10.0, 10.0).unwrap()
    });
    let (_, shapes) = sphere_arm();
    let q = joints_from_deg([20.0, 40.0, -80.0, 30.0, 0.0]);
    let target = free.fk(&q);
    let nearest = free.ik(&target, &q).unwrap();
    assert!((nearest.q - q).amax() < 1e-9);

    // An obstacle where that solution's elbow is.
    let elbow = free.link_frames(&q).links[1].translation.vector;
    let mut model = CollisionModel::new(&free, &shapes, true).unwrap();
    model.add_obstacle(&ball("post", elbow, 0.02)).unwrap();
    let arm = free.with_collision(model);

    let chosen = arm.ik(&target, &q).unwrap();
    assert_ne!(chosen.index, nearest.index);
    let report = arm.collision().unwrap().check(&arm, &chosen.q);
    assert!(!report.is_colliding(), "{report:?}");
    // It is the nearest of the free solutions.
    let all = arm.ik_candidates(&target, &q).unwrap();
    let blocked = &all.candidates[nearest.index];
    assert!(
        matches!(blocked.status, CandidateStatus::Collision { .. }),
        "{:?}",
        blocked.status
    );
    assert!(
        all.collisions(nearest.index)
            .iter()
            .any(|p| p.a == "elbow" && p.b == "post")
    );
    let best_free = all
        .solutions()
        .map(|c| c.displacement)
        .fold(f64::INFINITY, f64::min);
    assert!((chosen.displacement - best_free).abs() < 1e-12);

    // Turning the check off gives the colliding nearest solution back.
    let unchecked = arm
        .ik_with(
            &target,
            &q,
            IkOptions {
                check_collisions: false,
            },
        )
        .unwrap();
    assert_eq!(unchecked.index, nearest.index);

    // A wall of obstacles over every solution: the error names the pairs.
    let mut model = arm.collision().unwrap().clone();
    for c in all.solutions().chain(std::iter::once(blocked)) {
        let e = arm.link_frames(&c.q.unwrap()).links[1].translation.vector;
        model
            .add_obstacle(&ball(&format!("post{}", c.index), e, 0.02))
            .unwrap();
    }
    let walled = free.with_collision(model);
    let err = walled.ik(&target, &q).unwrap_err();
    let IkError::Collision { blocked } = &err else {
        panic!("{err}")
    };
    assert!(!blocked.is_empty() && blocked.iter().all(|(_, pairs)| !pairs.is_empty()));
    assert!(err.to_string().contains("elbow with post"), "{err}");
}

/// The sphere arm without limits and its model, built once (the pair search samples).
fn free_sphere_model() -> &'static (Arm, Vec<LinkShape>, CollisionModel) {
    static MODEL: std::sync::LazyLock<(Arm, Vec<LinkShape>, CollisionModel)> =
        std::sync::LazyLock::new(|| {
            let (arm, shapes) = sphere_arm();
            let free = (0..5).fold(arm, |a, j| a.with_limits(j, -10.0, 10.0).unwrap());
            let mut model = CollisionModel::new(&free, &shapes, true).unwrap();
            model
                .add_obstacle(&ball("ball", Vector3::new(0.2, 0.1, 0.2), 0.05))
                .unwrap();
            (free, shapes, model)
        });
    &MODEL
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// With spheres only, every checked distance has a closed form: a configuration reported
    /// free has every pair above the margin, and the minimum is the smallest of them.
    #[test]
    fn reports_agree_with_sphere_distances(q in prop::array::uniform5(-3.0..3.0f64), margin in 0.0..0.02f64) {
        let (free, shapes, model) = free_sphere_model();
        let model = model.clone().with_margin(margin).unwrap();
        let q = Joints::from(q);
        let lf = free.link_frames(&q);
        let frames = [lf.base, lf.links[0], lf.links[1], lf.links[2], lf.links[3], lf.links[4], lf.tool];
        let centre = |s: &LinkShape| frames[s.frame] * Point3::from(s.frame_from_shape.translation.vector);
        let radius = |s: &LinkShape| match s.shape { Shape::Sphere { radius } => radius, _ => unreachable!() };
        let mut distances = Vec::new();
        for &(i, j) in &model.pairs().links {
            let (a, b) = (&shapes[i], &shapes[j]);
            distances.push(((centre(a) - centre(b)).norm() - radius(a) - radius(b)).max(0.0));
        }
        for &i in &model.pairs().table {
            distances.push((centre(&shapes[i]).z - radius(&shapes[i])).max(0.0));
        }
        for s in shapes {
            distances.push(((centre(s).coords - Vector3::new(0.2, 0.1, 0.2)).norm() - radius(s) - 0.05).max(0.0));
        }
        let report = model.check(free, &q);
        let min = distances.iter().copied().fold(f64::INFINITY, f64::min);
        prop_assert!((report.min_distance - min).abs() < 1e-9, "{} vs {min}", report.min_distance);
        let colliding = distances.iter().filter(|&&d| d <= margin).count();
        prop_assert_eq!(report.colliding.len(), colliding);
        if !report.is_colliding() {
            prop_assert!(distances.iter().all(|&d| d > margin));
        }
    }
}

/// The Lab-Volt asset with its collision geometry, built once.
fn lab_volt() -> &'static Arm {
    static ARM: std::sync::LazyLock<Arm> = std::sync::LazyLock::new(|| {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/lv5150/lv5150.urdf"
        );
        let model =
            lv5150_kin::urdf::load_urdf(path, &lv5150_kin::urdf::UrdfOptions::default()).unwrap();
        let collision = CollisionModel::from_urdf(&model, true).unwrap();
        model.arm.with_collision(collision)
    });
    &ARM
}

#[test]
fn lab_volt_configurations_that_must_not_collide() {
    let arm = lab_volt();
    let model = arm.collision().unwrap();
    let mut poses = vec![arm.home()];
    poses.extend(
        lv5150_kin::paper::TABLE_2
            .iter()
            .map(|c| joints_from_deg(c.joints_deg)),
    );
    for q in poses {
        let report = model.check(arm, &q);
        assert!(!report.is_colliding(), "{q:?}: {report:?}");
        assert!(report.min_distance > 0.0 && report.closest.is_some());
    }
}

#[test]
fn lab_volt_configurations_that_must_collide() {
    let arm = lab_volt();
    let model = arm.collision().unwrap();
    // Gripper into the table: upper arm level, forearm straight down, gripper down.
    let into_table = joints_from_deg([0.0, 0.0, -90.0, 90.0, 0.0]);
    let report = model.check(arm, &into_table);
    assert!(
        report.colliding.iter().any(|p| p.b == "table"),
        "{report:?}"
    );
    // Forearm folded back onto the shoulder: the wrist runs into the turntable.
    let folded = joints_from_deg([0.0, 90.0, -165.0, 0.0, 0.0]);
    let report = model.check(arm, &folded);
    assert!(
        report
            .colliding
            .iter()
            .any(|p| p.a == "turntable" || p.b == "turntable"),
        "{report:?}"
    );
    // The wrist into an obstacle box.
    let mut with_box = model.clone();
    let wrist = arm.link_frames(&arm.home()).links[3].translation.vector;
    with_box
        .add_obstacle(&Obstacle {
            name: "crate".into(),
            root_from_shape: Isometry3::from_parts(
                Translation3::from(wrist + Vector3::new(0.0, 0.04, 0.0)),
                UnitQuaternion::identity(),
            ),
            shape: Shape::Cuboid {
                half_extents: Vector3::new(0.02, 0.02, 0.02),
            },
        })
        .unwrap();
    let report = with_box.check(arm, &arm.home());
    assert!(
        report
            .colliding
            .iter()
            .any(|p| p.a == "wrist" && p.b == "crate"),
        "{report:?}"
    );
}

#[test]
fn a_model_round_trips_through_its_spec() {
    let arm = lab_volt();
    let mut model = arm.collision().unwrap().clone().with_margin(0.002).unwrap();
    model
        .add_obstacle(&ball("ball", Vector3::new(0.2, 0.0, 0.1), 0.03))
        .unwrap();
    let json = serde_json::to_string(model.spec()).unwrap();
    let spec: lv5150_kin::CollisionSpec = serde_json::from_str(&json).unwrap();
    let back = CollisionModel::from_spec(&spec).unwrap();
    assert_eq!(back.spec(), model.spec());
    for q in [
        arm.home(),
        joints_from_deg([0.0, 0.0, -90.0, 90.0, 0.0]),
        joints_from_deg([30.0, 40.0, -100.0, 60.0, 10.0]),
    ] {
        assert_eq!(back.check(arm, &q), model.check(arm, &q));
    }
}

/// A cone-shaped mesh (points on a circle) was hulled with memory quadratic in the rim:
/// 10,000 rim points asked for 12 GB. The hull now comes from support points, within a
/// fraction of a percent of the true one.
#[test]
fn a_cone_with_a_dense_rim_hulls_in_bounded_memory() {
    use lv5150_kin::limits::HULL_POINT_BUDGET;
    let mut points = vec![Point3::new(0.0, 0.0, 0.1)];
    for k in 0..10_000 {
        let a = f64::from(k) * std::f64::consts::TAU / 10_000.0;
        points.push(Point3::new(0.05 * a.cos(), 0.05 * a.sin(), 0.0));
    }
    let reduced = lv5150_kin::hull_support_points(&points);
    assert!(reduced.len() <= HULL_POINT_BUDGET, "{}", reduced.len());
    // Every kept point is one of the input's, the apex among them.
    assert!(reduced.iter().any(|p| (p.z - 0.1).abs() < 1e-12));
    let arm = Arm::lab_volt_5150();
    let shape = LinkShape {
        link: "cone".into(),
        frame: 5,
        frame_from_shape: Isometry3::identity(),
        shape: Shape::ConvexHull { points },
    };
    let model = CollisionModel::new(&arm, &[shape], true).unwrap();
    assert_eq!(model.link_names(), vec!["cone"]);
}

/// Too many shapes are refused with the count; many small parts on two links are pruned by
/// their bounding spheres in the pair search.
#[test]
fn shape_counts_are_bounded_and_parts_pruned() {
    use lv5150_kin::limits::MAX_SHAPES;
    let arm = Arm::lab_volt_5150();
    let part = |link: &str, frame: usize, k: usize| LinkShape {
        link: link.into(),
        frame,
        frame_from_shape: Isometry3::translation(0.002 * k as f64, 0.0, 0.0),
        shape: Shape::Sphere { radius: 0.001 },
    };
    let too_many: Vec<LinkShape> = (0..=MAX_SHAPES).map(|k| part("a", 2, k)).collect();
    let e = CollisionModel::new(&arm, &too_many, false).unwrap_err();
    assert!(e.to_string().contains(&MAX_SHAPES.to_string()), "{e}");
    let mut two: Vec<LinkShape> = (0..80).map(|k| part("upper", 2, k)).collect();
    two.extend((0..80).map(|k| part("tool", 5, k)));
    let model = CollisionModel::new(&arm, &two, false).unwrap();
    assert_eq!(model.link_names().len(), 2);
}

/// Messages say what is wrong: a tiny size in significant digits, an empty name as empty,
/// `table` as taken.
#[test]
fn obstacle_messages_say_what_is_wrong() {
    use lv5150_kin::Obstacle;
    let arm = Arm::lab_volt_5150();
    let mut model = CollisionModel::new(&arm, &[], true).unwrap();
    let obstacle = |name: &str, r: f64| Obstacle {
        name: name.into(),
        root_from_shape: Isometry3::identity(),
        shape: Shape::Sphere { radius: r },
    };
    let e = model
        .add_obstacle(&obstacle("ball", 5e-324))
        .unwrap_err()
        .to_string();
    assert!(e.contains("5e-324"), "{e}");
    let e = model
        .add_obstacle(&obstacle("", 0.1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("empty"), "{e}");
    let e = model
        .add_obstacle(&obstacle("table", 0.1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("table plane"), "{e}");
}
