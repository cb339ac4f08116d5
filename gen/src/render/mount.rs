//! Where a source sits: fixed in the room, or carried by the robot.

use sneak_scenes::{RobotPose, Scene};

/// Where a radiated source sits.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Mount {
    /// Fixed in the room (world metres); furniture and the robot's body occlude it.
    Room([f64; 3]),
    /// On the robot (robot-frame metres); the body does not occlude its own sources.
    Robot([f64; 3]),
}

impl Mount {
    /// Where the source is (world metres) with the robot at `pose`.
    pub(crate) fn world(&self, pose: RobotPose) -> [f64; 3] {
        match *self {
            Mount::Room(p) => p,
            Mount::Robot(p) => pose.to_world(p),
        }
    }

    /// The simulator room the source is heard in with the robot at `pose`: a source drawn
    /// inside a box (the robot parked against it) sits on its surface, so that box does not
    /// occlude it; the body does not occlude its own sources.
    pub(crate) fn room(&self, scene: &Scene, pose: RobotPose) -> sneak_sim::Room {
        match self {
            Mount::Room(_) => {
                let at = self.world(pose);
                let mut r = scene.sim_room(pose);
                r.occluders.retain(|o| !o.contains(at));
                r
            }
            Mount::Robot(_) => scene.room.to_sim(),
        }
    }
}
