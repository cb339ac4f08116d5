//! Conversion of scenes to `sneak-sim` types: rooms with occluders, and mics.
//!
//! The simulator's room is rebuilt per robot pose because the robot's body is an occluder
//! that moves with it; furniture occluders are the same at every pose.

use crate::layout::{Pattern, WorldMic};
use crate::robot::RobotPose;
use crate::room::{OccluderBox, RoomSpec};
use crate::scene::Scene;
use sneak_sim::{Absorption, Bands, Directivity, Mic, Occluder, Room};

impl Pattern {
    /// The simulator's directivity for this pattern.
    pub fn to_sim(self) -> Directivity {
        match self {
            Pattern::Omni => Directivity::OMNI,
            Pattern::Subcardioid => Directivity::SUBCARDIOID,
            Pattern::Cardioid => Directivity::CARDIOID,
            Pattern::Supercardioid => Directivity::SUPERCARDIOID,
            Pattern::Hypercardioid => Directivity::HYPERCARDIOID,
            Pattern::Figure8 => Directivity::FIGURE8,
        }
    }
}

impl WorldMic {
    /// The simulator's mic (position m, look azimuth/elevation rad, linear gain).
    pub fn to_sim(&self) -> Mic {
        Mic {
            position_m: self.position_m,
            directivity: self.pattern.to_sim(),
            azimuth_rad: self.azimuth_rad,
            elevation_rad: self.elevation_rad,
            gain: self.gain,
            bands: self.bands.map(|b| b.to_sim()),
        }
    }
}

impl OccluderBox {
    /// The simulator's occluder for this box.
    pub fn to_sim(&self) -> Occluder {
        Occluder::cuboid(
            self.center_m,
            self.half_extents_m,
            self.yaw_rad,
            Bands(self.transmission),
        )
    }
}

impl RoomSpec {
    /// The simulator's room with only the furniture as occluders.
    pub fn to_sim(&self) -> Room {
        Room {
            size_m: self.size_m,
            walls: self
                .surface_absorption()
                .map(|a| Absorption::Bands(Bands(a))),
            occluders: self
                .furniture
                .iter()
                .map(|f| f.occluder().to_sim())
                .collect(),
        }
    }
}

impl Scene {
    /// The simulator's room with furniture and the robot's body (at `pose`) as occluders.
    pub fn sim_room(&self, pose: RobotPose) -> Room {
        let mut room = self.room.to_sim();
        room.occluders
            .extend(self.robot_occluders(pose).iter().map(OccluderBox::to_sim));
        room
    }

    /// The simulator's room at the robot's pose at `t_s` seconds.
    pub fn sim_room_at(&self, t_s: f64) -> Room {
        self.sim_room(self.robot_pose_at(t_s))
    }

    /// The simulator's mics at robot pose `pose`, in channel order, jitter applied.
    pub fn sim_mics(&self, pose: RobotPose) -> Vec<Mic> {
        self.layout
            .world_mics(pose, &self.mic_perturbation)
            .iter()
            .map(WorldMic::to_sim)
            .collect()
    }

    /// The simulator's mics at the robot's pose at `t_s` seconds.
    pub fn sim_mics_at(&self, t_s: f64) -> Vec<Mic> {
        self.sim_mics(self.robot_pose_at(t_s))
    }
}

#[cfg(test)]
mod tests {
    use crate::{MotionKind, Scene, SceneConfig};

    #[test]
    fn sim_room_is_valid_and_mics_are_inside_it_and_outside_occluders() {
        let mut cfg = SceneConfig::default();
        cfg.motion.kind = MotionKind::Dynamic;
        for seed in 0..50 {
            let scene = Scene::sample(&cfg, seed).unwrap();
            for t in [0.0, 10.0, 30.0] {
                let room = scene.sim_room_at(t);
                room.validate().unwrap();
                assert_eq!(room.occluders.len(), scene.room.furniture.len() + 3);
                for (i, m) in scene.sim_mics_at(t).iter().enumerate() {
                    m.validate("mic").unwrap();
                    room.check_point(&format!("mic {i}"), m.position_m).unwrap();
                }
            }
        }
    }
}
