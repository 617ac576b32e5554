//! The words a candidate and its errors are described in, at the bottom of the crate so
//! that `arm/`, `ik/`, `error/` and `collision/` all point down to it: its branch among the
//! eight (which way the shoulder faces, the signs of eqs. 35 and 40, elbow up or down), a set
//! of joints (those outside their limits, those clamped), and the pairs of bodies that
//! collide.

/// A pair of things that collide (distance at or below the margin).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CollidingPair {
    /// First body: a link name.
    pub a: String,
    /// Second body: a link name, `table`, or an obstacle's name.
    pub b: String,
    /// Their distance (m); 0 when they touch or overlap.
    pub distance: f64,
}

/// Which way the arm faces the target: θ1 = atan2(Py, Px) (eq. 28) or θ1 + π (eq. 29).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Shoulder {
    /// θ1 points at the tool point: the arm reaches forward.
    Front,
    /// θ1 + π: the arm reaches back over its own shoulder.
    Back,
}

/// The sign chosen for S234 in eq. (35), or for S3 in eq. (40).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Sign {
    /// The root taken with `−` (the paper's first sign of `∓`).
    Negative,
    /// The root taken with `+`.
    Positive,
}

/// Whether the elbow lies above or below the line from the shoulder axis to the wrist axis,
/// as a person sees it from the side the arm reaches to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Elbow {
    /// Elbow above the shoulder–wrist line.
    Up,
    /// Elbow below it.
    Down,
}

// The branch labels as every front end prints them (the CLI, the viewer, Python).

impl Shoulder {
    /// `front` or `back`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Shoulder::Front => "front",
            Shoulder::Back => "back",
        }
    }
}

impl Sign {
    /// `negative` or `positive`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Sign::Negative => "negative",
            Sign::Positive => "positive",
        }
    }

    /// `-` or `+`, for a table's narrow column.
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            Sign::Negative => "-",
            Sign::Positive => "+",
        }
    }
}

impl Elbow {
    /// `up` or `down`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Elbow::Up => "up",
            Elbow::Down => "down",
        }
    }
}

/// The branch of a candidate: its place among the eight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Branch {
    /// θ1 or θ1 + π.
    pub shoulder: Shoulder,
    /// Sign of S234 (eq. 35).
    pub wrist: Sign,
    /// Sign of S3 (eq. 40).
    pub elbow_sign: Sign,
}

impl Branch {
    /// The branch of candidate `index` (0 to 7): `index = 4·shoulder + 2·wrist + elbow`, with
    /// shoulder `Front` = 0, and for each sign `Negative` = 0 (the paper's `∓` order).
    #[must_use]
    pub fn of_index(index: usize) -> Branch {
        let sign = |b: bool| if b { Sign::Positive } else { Sign::Negative };
        Branch {
            shoulder: if index & 4 == 0 {
                Shoulder::Front
            } else {
                Shoulder::Back
            },
            wrist: sign(index & 2 != 0),
            elbow_sign: sign(index & 1 != 0),
        }
    }

    /// The position of this branch in the fixed order (0 to 7).
    #[must_use]
    pub fn index(self) -> usize {
        usize::from(self.shoulder == Shoulder::Back) * 4
            + usize::from(self.wrist == Sign::Positive) * 2
            + usize::from(self.elbow_sign == Sign::Positive)
    }

    /// Elbow up or down: with the arm facing the target (`Front`), a negative S3 folds the
    /// forearm down from a raised upper arm, so the elbow is up; reaching back, it is the
    /// other way round.
    #[must_use]
    pub fn elbow(self) -> Elbow {
        match (self.shoulder, self.elbow_sign) {
            (Shoulder::Front, Sign::Negative) | (Shoulder::Back, Sign::Positive) => Elbow::Up,
            _ => Elbow::Down,
        }
    }
}

/// A set of joints (indices 0 to 4), as a bit set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointSet(u8);

impl JointSet {
    /// The empty set.
    pub const EMPTY: JointSet = JointSet(0);

    /// Adds joint `i` (0 to 4); other indices are ignored.
    pub fn insert(&mut self, i: usize) {
        if i < 5 {
            self.0 |= 1 << i;
        }
    }

    /// Whether joint `i` is in the set.
    #[must_use]
    pub fn contains(self, i: usize) -> bool {
        i < 5 && self.0 & (1 << i) != 0
    }

    /// Whether the set is empty.
    #[must_use]
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The joints in the set, in increasing order.
    pub fn iter(self) -> impl Iterator<Item = usize> {
        (0..5).filter(move |&i| self.contains(i))
    }
}
