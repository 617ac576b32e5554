//! A gamepad as Teleop mode reads it: one [`PadReading`] of the standard layout a frame, turned
//! into the target's [`Jog`] the same way on the page (the browser's Gamepad API, in
//! `crate::web`) and in the window (`Gamepads`, feature `gamepad`, on gilrs).
//!
//! The mapping: the left stick moves the target in the view's horizontal plane (right, away
//! from the viewer), the right stick's vertical moves it up and down and its horizontal rolls
//! it, the d-pad's up and down pitch the approach.

use super::state::Jog;

/// Stick deflections smaller than this (of full travel) count as none: a resting stick
/// reads a few per cent off centre.
pub const DEAD_ZONE: f64 = 0.15;

/// One reading of a gamepad in the standard layout, each stick's vertical positive up.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PadReading {
    /// The left stick: right, up (−1 to 1).
    pub left: [f64; 2],
    /// The right stick: right, up (−1 to 1).
    pub right: [f64; 2],
    /// The d-pad's up and down buttons (0 to 1).
    pub dpad_up_down: [f64; 2],
}

impl PadReading {
    /// The jog this reading asks for: the dead zone applied, each value within −1 to 1 (a
    /// non-finite value counts as 0).
    ///
    /// ```
    /// use lv5150_viz::app::gamepad::PadReading;
    ///
    /// let pad = PadReading { left: [0.5, -1.0], right: [0.05, 0.8], dpad_up_down: [1.0, 0.0] };
    /// let jog = pad.jog();
    /// assert_eq!(jog.right_forward_up, [0.5, -1.0, 0.8]);
    /// assert_eq!(jog.pitch_roll, [1.0, 0.0]); // the right stick's 5 % is in the dead zone
    /// ```
    #[must_use]
    pub fn jog(&self) -> Jog {
        let stick = |v: f64| if v.abs() < DEAD_ZONE { 0.0 } else { v };
        let [up, down] = self.dpad_up_down;
        let asked = Jog {
            right_forward_up: [
                stick(self.left[0]),
                stick(self.left[1]),
                stick(self.right[1]),
            ],
            pitch_roll: [up - down, stick(self.right[0])],
        };
        // Adding nothing bounds each value and zeroes what is not finite.
        asked.plus(&Jog::default())
    }
}

/// The window's gamepads (feature `gamepad`): the first connected one is read once a frame.
#[cfg(all(feature = "gamepad", not(target_arch = "wasm32")))]
pub struct Gamepads {
    gilrs: gilrs::Gilrs,
}

#[cfg(all(feature = "gamepad", not(target_arch = "wasm32")))]
impl Gamepads {
    /// Opens the system's gamepads.
    ///
    /// # Errors
    /// Why the system's gamepads cannot be read (no input subsystem, no permission), as a
    /// sentence; the viewer then runs without one.
    pub fn new() -> Result<Self, String> {
        gilrs::Gilrs::new()
            .map(|gilrs| Self { gilrs })
            .map_err(|e| format!("no gamepad: {e}"))
    }

    /// The first connected gamepad's reading, after taking the events that came since the
    /// last call; `None` when none is connected.
    pub fn poll(&mut self) -> Option<PadReading> {
        while self.gilrs.next_event().is_some() {}
        let (_, pad) = self.gilrs.gamepads().find(|(_, p)| p.is_connected())?;
        let axis = |a: gilrs::Axis| f64::from(pad.value(a));
        let button = |b: gilrs::Button| pad.button_data(b).map_or(0.0, |d| f64::from(d.value()));
        Some(PadReading {
            left: [axis(gilrs::Axis::LeftStickX), axis(gilrs::Axis::LeftStickY)],
            right: [
                axis(gilrs::Axis::RightStickX),
                axis(gilrs::Axis::RightStickY),
            ],
            dpad_up_down: [
                button(gilrs::Button::DPadUp),
                button(gilrs::Button::DPadDown),
            ],
        })
    }
}

#[cfg(test)]
#[allow(
    clippy::float_cmp,
    reason = "the jog carries the reading's values unchanged, exactly"
)]
mod tests {
    use super::*;

    #[test]
    fn a_resting_pad_asks_for_nothing() {
        let pad = PadReading {
            left: [0.1, -0.14],
            right: [-0.149, 0.0],
            dpad_up_down: [0.0, 0.0],
        };
        assert!(pad.jog().is_zero());
    }

    #[test]
    fn each_control_drives_its_own_motion() {
        let jog = PadReading {
            left: [-0.7, 0.3],
            right: [0.9, -0.4],
            dpad_up_down: [0.0, 1.0],
        }
        .jog();
        assert_eq!(jog.right_forward_up, [-0.7, 0.3, -0.4]);
        assert_eq!(jog.pitch_roll, [-1.0, 0.9]);
    }

    #[test]
    fn hostile_readings_are_bounded() {
        let jog = PadReading {
            left: [f64::NAN, 7.0],
            right: [f64::NEG_INFINITY, -3.0],
            dpad_up_down: [2.0, 0.0],
        }
        .jog();
        assert_eq!(jog.right_forward_up, [0.0, 1.0, -1.0]);
        assert_eq!(jog.pitch_roll, [1.0, 0.0]);
    }
}
