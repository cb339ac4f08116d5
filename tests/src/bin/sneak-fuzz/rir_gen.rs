//! Random rooms, sources, microphones and options for the rir target.

use crate::mutate::{Rng, chance, log_uniform, pick, wild};
use crate::rir::RirCase;
use rand::RngExt;
use sneak_sim::{
    Absorption, Bands, Convention, Directivity, HighPass, Hybrid, Mic, Occluder, RandomIsm,
    RirOptions, Room, SPEED_OF_SOUND_M_S, Source,
};

fn rir_bands(rng: &mut Rng, w: f64) -> Bands {
    Bands(std::array::from_fn(|_| {
        if chance(rng, w / 4.0) {
            wild(rng)
        } else {
            rng.random::<f64>()
        }
    }))
}

fn rir_absorption(rng: &mut Rng, w: f64) -> Absorption {
    if chance(rng, w) {
        return Absorption::Scalar(*pick(
            rng,
            &[
                f64::NAN,
                -0.1,
                1.1,
                1.0 + 1e-12,
                f64::INFINITY,
                f64::NEG_INFINITY,
                -1e-300,
            ],
        ));
    }
    match rng.random_range(0..10) {
        0..=6 => Absorption::Scalar(match rng.random_range(0..12) {
            0 => 0.0,
            1 => 1.0,
            2 => -0.0,
            3 => 1.0 - 1e-15,
            _ => rng.random::<f64>(),
        }),
        _ => Absorption::Bands(rir_bands(rng, w)),
    }
}

fn rir_dim(rng: &mut Rng, w: f64) -> f64 {
    if chance(rng, w) {
        *pick(
            rng,
            &[
                0.0,
                -1.0,
                f64::NAN,
                f64::INFINITY,
                5e-324,
                1.3e-309,
                0.1 - 1e-12,
                0.099_999_999,
                1e4 + 1.0,
                1e308,
                f64::MIN_POSITIVE,
                1e5,
                -0.0,
                1e-3,
            ],
        )
    } else if chance(rng, 0.05) {
        *pick(rng, &[0.1, 0.1 + 1e-15, 0.100_001, 1e4, 1e3, 0.2, 100.0])
    } else {
        log_uniform(rng, 0.1, 30.0)
    }
}

fn rir_point(rng: &mut Rng, size: [f64; 3], w: f64) -> [f64; 3] {
    if chance(rng, w) {
        return match rng.random_range(0..3) {
            0 => std::array::from_fn(|a| {
                if chance(rng, 0.4) {
                    wild(rng)
                } else {
                    rng.random::<f64>() * size[a]
                }
            }),
            1 => std::array::from_fn(|a| {
                if chance(rng, 0.5) {
                    size[a] * (1.0 + 1e-9 + rng.random::<f64>())
                } else {
                    rng.random::<f64>() * size[a]
                }
            }),
            _ => std::array::from_fn(|a| {
                if chance(rng, 0.5) {
                    -1e-12
                } else {
                    rng.random::<f64>() * size[a]
                }
            }),
        };
    }
    match rng.random_range(0..20) {
        0..=16 => std::array::from_fn(|a| rng.random::<f64>() * size[a]),
        _ => std::array::from_fn(|a| match rng.random_range(0..3) {
            0 => 0.0,
            1 => size[a],
            _ => rng.random::<f64>() * size[a],
        }),
    }
}

fn unit_vec(rng: &mut Rng) -> [f64; 3] {
    let v: [f64; 3] = std::array::from_fn(|_| rng.random::<f64>() * 2.0 - 1.0);
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt().max(1e-9);
    v.map(|x| x / n)
}

/// A random case. Half the cases are meant to be valid (w = 0: sane ranges, boundary
/// positions, the smallest legal distances); in the other half each knob is wild with
/// probability w.
pub(crate) fn gen_rir(rng: &mut Rng, budget: f64) -> RirCase {
    let w = if chance(rng, 0.5) { 0.0 } else { 0.04 };
    let size = if chance(rng, 0.2) {
        let d = rir_dim(rng, w);
        [d, d, rir_dim(rng, w)]
    } else {
        [rir_dim(rng, w), rir_dim(rng, w), rir_dim(rng, w)]
    };
    let walls = if chance(rng, 0.4) {
        [rir_absorption(rng, w); 6]
    } else {
        std::array::from_fn(|_| rir_absorption(rng, w))
    };
    let fin = size.map(|l| {
        if l.is_finite() && l > 0.0 {
            l.min(1e4)
        } else {
            5.0
        }
    });
    let mut occluders = Vec::new();
    if chance(rng, 0.3) {
        for _ in 0..rng.random_range(1..4) {
            let center = rir_point(rng, fin, w);
            let he: [f64; 3] = std::array::from_fn(|_| {
                if chance(rng, w) {
                    *pick(
                        rng,
                        &[0.0, -1.0, f64::NAN, f64::INFINITY, 1e39, 1e-40, 1e30],
                    )
                } else {
                    log_uniform(rng, 0.01, 1.5)
                }
            });
            let yaw = if chance(rng, w) {
                wild(rng)
            } else {
                rng.random::<f64>() * 7.0
            };
            let tr = if chance(rng, 0.5) {
                Bands::splat(rng.random::<f64>())
            } else {
                rir_bands(rng, w)
            };
            occluders.push(Occluder::cuboid(center, he, yaw, tr));
        }
    }
    let room = Room {
        size_m: size,
        walls,
        occluders,
    };
    let n_mics = if chance(rng, w) {
        *pick(rng, &[0, 64])
    } else {
        match rng.random_range(0..10) {
            0..=4 => 4,
            5 => 8,
            _ => rng.random_range(1..=8),
        }
    };
    let array_center = rir_point(rng, fin, w);
    let mics: Vec<Mic> = (0..n_mics)
        .map(|_| {
            let position = if chance(rng, 0.6) {
                let d = unit_vec(rng).map(|x| x * rng.random::<f64>() * 0.4);
                std::array::from_fn(|a| (array_center[a] + d[a]).clamp(0.0, fin[a]))
            } else {
                rir_point(rng, fin, w)
            };
            let p = if chance(rng, w) {
                *pick(rng, &[-0.1, 1.1, f64::NAN, f64::INFINITY, -1e-300])
            } else if chance(rng, 0.4) {
                *pick(rng, &[0.0, 0.25, 0.37, 0.5, 0.75, 1.0, -0.0])
            } else {
                rng.random::<f64>()
            };
            let az = if chance(rng, w) {
                wild(rng)
            } else {
                rng.random::<f64>() * 12.0 - 6.0
            };
            let el = if chance(rng, w) {
                wild(rng)
            } else {
                rng.random::<f64>() * 3.2 - 1.6
            };
            let mut m = Mic::new(position, Directivity { p }, az, el);
            if chance(rng, w) {
                m.gain = wild(rng);
            } else if chance(rng, 0.15) {
                let g = rng.random::<f64>() * 2.0;
                m.gain = *pick(rng, &[0.0, 1e-300, 1e6, g]);
            }
            m
        })
        .collect();
    let mut src = rir_point(rng, fin, w);
    if !mics.is_empty() && chance(rng, 0.15) {
        let m = pick(rng, &mics).position_m;
        let d = if chance(rng, w * 5.0) {
            *pick(rng, &[0.0, 1e-300, 1e-12, 1e-6, 0.001, 0.009_999_9])
        } else {
            *pick(rng, &[0.010_000_001, 0.010_001, 0.011, 0.02, 0.05])
        };
        let u = unit_vec(rng);
        src = std::array::from_fn(|a| m[a] + u[a] * d);
    }
    if !room.occluders.is_empty() && chance(rng, w * 2.0) {
        let t = room.occluders[0].pose.translation;
        src = [t.x as f64, t.y as f64, t.z as f64];
    }
    let mut source = Source::omni(src);
    if chance(rng, 0.25) {
        let look = if chance(rng, w * 3.0) {
            *pick(
                rng,
                &[
                    [0.0; 3],
                    [f64::NAN, 0.0, 1.0],
                    [1e-300, 0.0, 0.0],
                    [1e200, 1e200, 0.0],
                    [f64::INFINITY, 0.0, 0.0],
                ],
            )
        } else {
            let u = unit_vec(rng);
            let k = *pick(rng, &[1.0, 1e-6, 1e6]);
            u.map(|x| x * k)
        };
        let p = if chance(rng, w) {
            wild(rng)
        } else {
            rng.random::<f64>()
        };
        source.directivity = Some((Directivity { p }, look));
    }
    let fs = if chance(rng, w * 2.0) {
        *pick(
            rng,
            &[
                0.0,
                -1.0,
                f64::NAN,
                f64::INFINITY,
                1.0,
                0.5,
                1e-300,
                1e12,
                1e308,
                3.0,
                1e6,
            ],
        )
    } else {
        match rng.random_range(0..10) {
            0..=6 => *pick(
                rng,
                &[8000.0, 16000.0, 22050.0, 44100.0, 44100.0, 48000.0, 96000.0],
            ),
            _ => log_uniform(rng, 100.0, 200_000.0),
        }
    };
    let c = if chance(rng, w * 2.0) {
        *pick(
            rng,
            &[
                0.0,
                f64::NAN,
                1e-3,
                1.0,
                1e8,
                1e308,
                -SPEED_OF_SOUND_M_S,
                f64::INFINITY,
                1e-300,
            ],
        )
    } else {
        match rng.random_range(0..10) {
            0..=6 => SPEED_OF_SOUND_M_S,
            _ => log_uniform(rng, 50.0, 5000.0),
        }
    };
    let f = if fs.is_finite() && fs > 0.0 {
        fs
    } else {
        44100.0
    };
    let length_s = if chance(rng, w * 2.0) {
        *pick(
            rng,
            &[
                0.0,
                f64::NAN,
                1e-9,
                0.49 / f,
                1e3,
                1e308,
                -1.0,
                1e-300,
                f64::INFINITY,
            ],
        )
    } else if chance(rng, 0.05) {
        *pick(rng, &[1.0 / f, 0.5 / f, 2.0 / f, 100.0 / f])
    } else {
        log_uniform(rng, 1e-4, 0.3)
    };
    let max_order = match rng.random_range(0..10) {
        0..=4 => None,
        5..=7 => Some(rng.random_range(0..6)),
        _ => Some(*pick(
            rng,
            &[0, 1, 100, 1000, u32::MAX, u32::MAX - 1, 1 << 31],
        )),
    };
    let fd_taps = if chance(rng, w * 2.0) {
        *pick(rng, &[0, 1, 4097, usize::MAX, 1 << 40])
    } else {
        match rng.random_range(0..10) {
            0..=5 => *pick(rng, &[81, 33, 352, 17]),
            6..=8 => rng.random_range(2..200),
            _ => *pick(rng, &[2, 3, 4, 4095, 4096]),
        }
    };
    let random_ism = if chance(rng, 0.35) {
        let d = if chance(rng, w * 3.0) {
            *pick(rng, &[1.0001, f64::NAN, f64::INFINITY, -1e-9])
        } else if chance(rng, 0.1) {
            *pick(rng, &[0.0, 1.0, -0.0])
        } else {
            rng.random::<f64>() * 0.1
        };
        Some(RandomIsm {
            max_displacement_m: d,
            seed: rng.random(),
        })
    } else {
        None
    };
    let hybrid = if chance(rng, 0.45) {
        let t = if chance(rng, w * 3.0) {
            *pick(rng, &[f64::NAN, -1.0, f64::INFINITY, -1e-300])
        } else if chance(rng, 0.15) {
            *pick(rng, &[0.0, 1e-300, 1e-9, 5.0, 1e300, length_s])
        } else {
            rng.random::<f64>() * length_s.abs().min(1.0)
        };
        Some(Hybrid {
            transition_s: t,
            seed: rng.random(),
        })
    } else {
        None
    };
    let work_budget = if chance(rng, w) {
        *pick(rng, &[0.0, -1.0, f64::NAN, f64::INFINITY, 1e3, 1e-300])
    } else {
        budget
    };
    let opts = RirOptions {
        fs_hz: fs,
        c_m_s: c,
        length_s,
        max_order,
        convention: if chance(rng, 0.5) {
            Convention::RirGenerator
        } else {
            Convention::Pyroomacoustics
        },
        high_pass: if chance(rng, 0.5) {
            HighPass::None
        } else {
            HighPass::AllenBerkley
        },
        fd_taps,
        air_absorption: chance(rng, 0.3),
        random_ism,
        hybrid,
        frequency_dependent: chance(rng, 0.15),
        work_budget,
    };
    RirCase {
        room,
        source,
        mics,
        opts,
    }
}
