//! The encoding of a run log's messages: JSON or the ROS 2 profile.

/// The encoding of a run log's messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LogFormat {
    /// JSON messages with JSON-Schema schemas (the Foxglove layout's
    /// `sph.*` and `foxglove.*` types).
    #[default]
    Json,
    /// The `ros2` profile: `ros2msg` schemas, CDR messages (ROS 2 tools,
    /// rosbag2, `rosbags`).
    Ros2,
}

sph_core::registry! {
    impl LogFormat as "log_format" {
        Json => "json",
        Ros2 => "ros2",
    }
    unknown: crate::error::Error = crate::names::unknown_name;
}

impl LogFormat {
    /// The MCAP header's profile of a log in this format.
    pub(crate) fn profile(self) -> &'static str {
        match self {
            LogFormat::Json => "",
            LogFormat::Ros2 => "ros2",
        }
    }
}
