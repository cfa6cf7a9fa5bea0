//! The fixed layout of the 24-element state vector.
//!
//! Twelve degrees of freedom (positions, m) followed by their twelve
//! velocities (m/s) at the same index plus [`VELOCITY_OFFSET`]. Naming: `c` is
//! the shaft centre, `r`/`l` the right/left bearing, `1` the inner ring, `2`
//! the outer ring, `b` the unit resonator (Eqs. 1–4).
//!
//! | index | DOF | | index | DOF |
//! |---|---|---|---|---|
//! | 0 | x_c  | | 6  | y_rb |
//! | 1 | y_c  | | 7  | x_l1 |
//! | 2 | x_r1 | | 8  | y_l1 |
//! | 3 | y_r1 | | 9  | x_l2 |
//! | 4 | x_r2 | | 10 | y_l2 |
//! | 5 | y_r2 | | 11 | y_lb |

/// Number of mechanical degrees of freedom.
pub const DOF_COUNT: usize = 12;
/// Length of the first-order state vector (positions then velocities).
pub const STATE_LEN: usize = 2 * DOF_COUNT;
/// Offset from a position's index to its velocity's index.
pub const VELOCITY_OFFSET: usize = DOF_COUNT;

/// A degree of freedom; `as usize` is its position index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(usize)]
pub enum Dof {
    /// Shaft centre, horizontal.
    XC = 0,
    /// Shaft centre, vertical.
    YC = 1,
    /// Right bearing inner ring, horizontal.
    XR1 = 2,
    /// Right bearing inner ring, vertical.
    YR1 = 3,
    /// Right bearing outer ring, horizontal.
    XR2 = 4,
    /// Right bearing outer ring, vertical.
    YR2 = 5,
    /// Right unit resonator, vertical.
    YRB = 6,
    /// Left bearing inner ring, horizontal.
    XL1 = 7,
    /// Left bearing inner ring, vertical.
    YL1 = 8,
    /// Left bearing outer ring, horizontal.
    XL2 = 9,
    /// Left bearing outer ring, vertical.
    YL2 = 10,
    /// Left unit resonator, vertical.
    YLB = 11,
}

impl Dof {
    /// All twelve, in state order.
    pub const ALL: [Dof; DOF_COUNT] = [
        Dof::XC,
        Dof::YC,
        Dof::XR1,
        Dof::YR1,
        Dof::XR2,
        Dof::YR2,
        Dof::YRB,
        Dof::XL1,
        Dof::YL1,
        Dof::XL2,
        Dof::YL2,
        Dof::YLB,
    ];

    /// Index of this DOF's position (m) in the state vector.
    #[inline]
    pub const fn position(self) -> usize {
        self as usize
    }

    /// Index of this DOF's velocity (m/s) in the state vector; in dy/dt the
    /// same index holds its acceleration (m/s²).
    #[inline]
    pub const fn velocity(self) -> usize {
        self as usize + VELOCITY_OFFSET
    }

    /// Short name as in the paper (`x_c`, `y_r1`, …).
    pub const fn name(self) -> &'static str {
        match self {
            Dof::XC => "x_c",
            Dof::YC => "y_c",
            Dof::XR1 => "x_r1",
            Dof::YR1 => "y_r1",
            Dof::XR2 => "x_r2",
            Dof::YR2 => "y_r2",
            Dof::YRB => "y_rb",
            Dof::XL1 => "x_l1",
            Dof::YL1 => "y_l1",
            Dof::XL2 => "x_l2",
            Dof::YL2 => "y_l2",
            Dof::YLB => "y_lb",
        }
    }
}

/// Which of the two axle-box bearings.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// Right-end bearing (Eq. 2); the default place for a fault.
    #[default]
    Right,
    /// Left-end bearing (Eq. 3).
    Left,
}

impl Side {
    /// Both sides, right first.
    pub const BOTH: [Side; 2] = [Side::Right, Side::Left];

    /// The DOFs of this bearing: (inner x, inner y, outer x, outer y, resonator y).
    pub const fn dofs(self) -> BearingDofs {
        match self {
            Side::Right => BearingDofs {
                inner_x: Dof::XR1,
                inner_y: Dof::YR1,
                outer_x: Dof::XR2,
                outer_y: Dof::YR2,
                resonator_y: Dof::YRB,
            },
            Side::Left => BearingDofs {
                inner_x: Dof::XL1,
                inner_y: Dof::YL1,
                outer_x: Dof::XL2,
                outer_y: Dof::YL2,
                resonator_y: Dof::YLB,
            },
        }
    }
}

/// The five DOFs of one bearing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BearingDofs {
    pub inner_x: Dof,
    pub inner_y: Dof,
    pub outer_x: Dof,
    pub outer_y: Dof,
    pub resonator_y: Dof,
}
