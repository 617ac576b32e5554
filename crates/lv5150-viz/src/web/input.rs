//! DOM input (forwarded by `web/main.js` as plain numbers and strings) turned into egui's
//! events. Coordinates are CSS pixels relative to the canvas, which are egui points.

use egui::{Event, Key, Modifiers, MouseWheelSource, MouseWheelUnit, PointerButton, Pos2};
use egui::{TouchDeviceId, TouchId, TouchPhase, Vec2};

/// Events gathered between two frames.
#[derive(Debug, Default)]
pub(super) struct InputQueue {
    pub events: Vec<Event>,
    pub modifiers: Modifiers,
    pub focused: bool,
    /// When each pointer button event of `events` happened (s, the DOM event's
    /// `timeStamp`), in their order.
    pub button_times: std::collections::VecDeque<Option<f64>>,
}

/// Events kept at most between two frames (a stalled tab must not grow without bound).
const MAX_EVENTS: usize = 4096;

fn finite(v: f32) -> f32 {
    if v.is_finite() { v } else { 0.0 }
}

/// The keys that zoom the page with Ctrl or Cmd held (`=` is `+` without shift).
pub(super) fn is_browser_zoom_key(name: &str) -> bool {
    matches!(name, "+" | "=" | "-" | "_" | "0")
}

fn pos(x: f32, y: f32) -> Pos2 {
    Pos2::new(finite(x), finite(y))
}

impl InputQueue {
    /// The events for one frame: all gathered, up to and including the first pointer
    /// button press or release, and when that button event happened; the rest wait for the
    /// next frame ([`InputQueue::pending`]).
    ///
    /// egui times a click by its frames' times: a tap whose press and release come in two
    /// frames a second apart (a slow phone) would be a long press, lost. So a frame takes
    /// one button event at most and is given that event's own time: the press and the
    /// release of a tap are as far apart as the finger made them, at any frame rate.
    pub fn take_frame(&mut self) -> (Vec<Event>, Option<f64>) {
        let cut = self
            .events
            .iter()
            .position(|e| matches!(e, Event::PointerButton { .. }));
        let Some(cut) = cut else {
            return (std::mem::take(&mut self.events), None);
        };
        let rest = self.events.split_off(cut + 1);
        let time = self.button_times.pop_front().flatten();
        (std::mem::replace(&mut self.events, rest), time)
    }

    /// Whether events wait for the next frame.
    pub fn pending(&self) -> bool {
        !self.events.is_empty()
    }

    fn push(&mut self, event: Event) {
        if self.events.len() < MAX_EVENTS {
            self.events.push(event);
        }
    }

    /// `bits`: 1 shift, 2 ctrl, 4 alt, 8 meta (the page packs the DOM event's flags).
    pub fn set_modifiers(&mut self, bits: u8) {
        let (shift, ctrl, alt, meta) = (bits & 1 != 0, bits & 2 != 0, bits & 4 != 0, bits & 8 != 0);
        let modifiers = Modifiers {
            alt,
            ctrl,
            shift,
            mac_cmd: false,
            command: ctrl || meta,
        };
        if modifiers != self.modifiers {
            self.modifiers = modifiers;
            self.push(Event::ModifiersChanged(modifiers));
        }
    }

    pub fn pointer_moved(&mut self, x: f32, y: f32) {
        self.push(Event::PointerMoved(pos(x, y)));
    }

    /// `button` as the DOM numbers it: 0 primary, 1 middle, 2 secondary, 3 back, 4 forward;
    /// `time_s` when it happened (the event's `timeStamp`, s), if known.
    pub fn pointer_button(
        &mut self,
        x: f32,
        y: f32,
        button: u16,
        pressed: bool,
        time_s: Option<f64>,
    ) {
        if self.events.len() >= MAX_EVENTS {
            return;
        }
        self.button_times
            .push_back(time_s.filter(|t| t.is_finite()));
        let button = match button {
            1 => PointerButton::Middle,
            2 => PointerButton::Secondary,
            3 => PointerButton::Extra1,
            4 => PointerButton::Extra2,
            _ => PointerButton::Primary,
        };
        self.push(Event::PointerButton {
            pos: pos(x, y),
            button,
            pressed,
            modifiers: self.modifiers,
        });
    }

    pub fn pointer_gone(&mut self) {
        self.push(Event::PointerGone);
    }

    /// `phase`: 0 start, 1 move, 2 end, 3 cancel.
    pub fn touch(&mut self, id: u32, phase: u8, x: f32, y: f32) {
        let phase = match phase {
            0 => TouchPhase::Start,
            1 => TouchPhase::Move,
            2 => TouchPhase::End,
            _ => TouchPhase::Cancel,
        };
        self.push(Event::Touch {
            device_id: TouchDeviceId(0),
            id: TouchId(u64::from(id)),
            phase,
            pos: pos(x, y),
            force: None,
        });
    }

    /// `mode` as `WheelEvent.deltaMode`: 0 pixels, 1 lines, 2 pages. The DOM's deltas point
    /// down and right for a scroll towards the content's end; egui's point the other way.
    pub fn wheel(&mut self, dx: f32, dy: f32, mode: u32) {
        let unit = match mode {
            1 => MouseWheelUnit::Line,
            2 => MouseWheelUnit::Page,
            _ => MouseWheelUnit::Point,
        };
        let delta = -Vec2::new(finite(dx), finite(dy));
        if self.modifiers.ctrl {
            // A pinch on a trackpad arrives as a wheel with ctrl.
            self.push(Event::Zoom((delta.y / 200.0).exp()));
        } else {
            self.push(Event::MouseWheel {
                unit,
                delta,
                phase: TouchPhase::Move,
                source: MouseWheelSource::Unknown,
                modifiers: self.modifiers,
            });
        }
    }

    /// A key by its DOM `key` name. Returns whether egui knows the key (the page then stops
    /// the browser's default action for it). Ctrl (or Cmd) with `+`, `-` or `0` is the
    /// browser's zoom: not the viewer's.
    pub fn key(&mut self, name: &str, pressed: bool, repeat: bool) -> bool {
        if self.modifiers.command && is_browser_zoom_key(name) {
            return false;
        }
        let key = Key::from_name(name);
        if let Some(key) = key {
            self.push(Event::Key {
                key,
                physical_key: None,
                pressed,
                repeat,
                modifiers: self.modifiers,
            });
            if pressed && self.modifiers.command {
                match key {
                    Key::C => self.push(Event::Copy),
                    Key::X => self.push(Event::Cut),
                    _ => {}
                }
            }
        }
        // Printable characters are text, unless a shortcut.
        let mut chars = name.chars();
        if pressed && !self.modifiers.command && chars.next().is_some() && chars.next().is_none() {
            self.push(Event::Text(name.to_owned()));
        }
        key.is_some()
    }

    pub fn paste(&mut self, text: &str) {
        self.push(Event::Paste(text.to_owned()));
    }

    pub fn focus(&mut self, focused: bool) {
        self.focused = focused;
        self.push(Event::WindowFocused(focused));
    }
}
