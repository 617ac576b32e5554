//! The torque view: [`numbers`] (each joint's torque against its effort limit, from the core's
//! dynamics model) and [`view`] (the bars and the plot over a move, drawn with egui).

pub mod numbers;
pub mod view;
