//! The paper's data: Table 2, for tests, examples and the command line.

/// One case of the paper's Table 2 ("Comparison between real and virtual configuration").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table2Case {
    /// Case number, 1 to 4.
    pub case: u8,
    /// θ1 … θ5 (deg).
    pub joints_deg: [f64; 5],
    /// The "virtual end-effector position" column (mm), in the table-top frame. Case 4's Py
    /// is printed as 190.02, a misprint for 90.02 (Py/Px = tan 25.35°).
    pub virtual_mm: [f64; 3],
    /// The "actual end-effector position" column (mm), measured on the real arm.
    pub actual_mm: [f64; 3],
}

/// Table 2 of the paper, case 4's misprint corrected (see [`Table2Case::virtual_mm`]).
pub const TABLE_2: [Table2Case; 4] = [
    Table2Case {
        case: 1,
        joints_deg: [45.0, 24.0, -128.0, 104.0, 0.0],
        virtual_mm: [90.12, 90.12, 33.19],
        actual_mm: [90.1, 90.1, 33.18],
    },
    Table2Case {
        case: 2,
        joints_deg: [64.65, 25.09, -103.5, 78.4, 0.0],
        virtual_mm: [90.02, 190.04, 34.72],
        actual_mm: [90.06, 190.1, 34.74],
    },
    Table2Case {
        case: 3,
        joints_deg: [45.0, 19.12, -81.12, 62.01, 0.0],
        virtual_mm: [190.15, 190.15, 34.72],
        actual_mm: [190.14, 190.14, 34.72],
    },
    Table2Case {
        case: 4,
        joints_deg: [25.35, 25.1, -103.5, 78.41, 0.0],
        virtual_mm: [190.04, 90.02, 34.72],
        actual_mm: [190.05, 90.04, 34.74],
    },
];
