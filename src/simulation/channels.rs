//! The recorded channels of a simulation, in file order.

use crate::model::SensorOutputs;

/// A recorded channel: its name (unit in the name) and unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct ChannelInfo {
    /// Channel name with its unit, e.g. `right_outer_y_m_s2`.
    pub name: &'static str,
    /// The quantity alone, e.g. `right_outer_y`.
    pub quantity: &'static str,
    /// The unit as an identifier, e.g. `m_s2` (the name's suffix).
    pub unit_id: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
}

/// Number of recorded channels.
pub const CHANNEL_COUNT: usize = 8;

/// Channels in the order they are written (WAV channel index = position).
pub const CHANNELS: [ChannelInfo; CHANNEL_COUNT] = [
    ChannelInfo {
        name: "right_outer_x_m_s2",
        quantity: "right_outer_x",
        unit_id: "m_s2",
        unit: "m/s^2",
        description: "right bearing, outer ring, horizontal acceleration",
    },
    ChannelInfo {
        name: "right_outer_y_m_s2",
        quantity: "right_outer_y",
        unit_id: "m_s2",
        unit: "m/s^2",
        description: "right bearing, outer ring, vertical acceleration",
    },
    ChannelInfo {
        name: "right_resonator_y_m_s2",
        quantity: "right_resonator_y",
        unit_id: "m_s2",
        unit: "m/s^2",
        description: "right bearing, unit resonator, vertical acceleration",
    },
    ChannelInfo {
        name: "left_outer_x_m_s2",
        quantity: "left_outer_x",
        unit_id: "m_s2",
        unit: "m/s^2",
        description: "left bearing, outer ring, horizontal acceleration",
    },
    ChannelInfo {
        name: "left_outer_y_m_s2",
        quantity: "left_outer_y",
        unit_id: "m_s2",
        unit: "m/s^2",
        description: "left bearing, outer ring, vertical acceleration",
    },
    ChannelInfo {
        name: "left_resonator_y_m_s2",
        quantity: "left_resonator_y",
        unit_id: "m_s2",
        unit: "m/s^2",
        description: "left bearing, unit resonator, vertical acceleration",
    },
    ChannelInfo {
        name: "shaft_speed_rpm",
        quantity: "shaft_speed",
        unit_id: "rpm",
        unit: "rpm",
        description: "true shaft speed",
    },
    ChannelInfo {
        name: "shaft_angle_rad",
        quantity: "shaft_angle",
        unit_id: "rad",
        unit: "rad",
        description: "true shaft angle (exact integral of the speed)",
    },
];

/// Channels that carry vibration (and get measurement noise); the rest are
/// ground truth.
pub const ACCELERATION_CHANNELS: usize = 6;

/// Index of a channel by name.
pub fn channel_index(name: &str) -> Option<usize> {
    CHANNELS.iter().position(|c| c.name == name)
}

/// One output frame in [`CHANNELS`] order.
pub fn frame(o: &SensorOutputs) -> [f64; CHANNEL_COUNT] {
    [
        o.right.outer_x_m_per_s2,
        o.right.outer_y_m_per_s2,
        o.right.resonator_y_m_per_s2,
        o.left.outer_x_m_per_s2,
        o.left.outer_y_m_per_s2,
        o.left.resonator_y_m_per_s2,
        o.shaft_speed_rpm,
        o.shaft_angle_rad,
    ]
}
