//! The observation layout: one typed value per environment listing its named groups (runs of
//! whole quaternion groups of four, a preview distance's pair aside) and, per entry, its corner
//! or track, its [`Quantity`], its scale and its mirror partner and sign. The writer
//! (`observation.rs`), the entry names, the mirror, skyhook and groundhook and the LQG's
//! measurement model all read it; `docs/env.md#observations` lists it.
use super::config::{EnvConfig, ObservationMode};
use super::plant::CarKind;

/// Pascal to megapascal: chamber pressures are observed in MPa.
pub const MPA_PER_PA: f64 = 1e-6;

/// What an observation entry measures, before its scale (its unit in brackets).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Quantity {
    /// Body heave acceleration z̈ [m/s²] (the accelerometer at the centre of gravity).
    HeaveAcc,
    /// Body roll acceleration θ̈ [rad/s²].
    RollAcc,
    /// Body pitch acceleration φ̈ [rad/s²] (full car).
    PitchAcc,
    /// Body heave rate ż [m/s].
    HeaveRate,
    /// Body roll rate θ̇ [rad/s] (the gyro).
    RollRate,
    /// Body pitch rate φ̇ [rad/s] (full car).
    PitchRate,
    /// Body heave z [m].
    Heave,
    /// Roll angle θ [rad] (+ right side up).
    Roll,
    /// Pitch angle φ [rad] (full car, + nose up).
    Pitch,
    /// Wheel heave x_u [m], per corner.
    WheelHeave,
    /// Wheel heave rate ẋ_u [m/s], per corner.
    WheelRate,
    /// Strut travel s [m] (the ride-height sensor), per corner.
    Travel,
    /// Strut travel rate ṡ [m/s], per corner.
    TravelRate,
    /// Lower-chamber pressure of the strut cylinder relative to equilibrium [MPa], per corner
    /// (0 without HIS).
    LowerChamberDp,
    /// Upper-chamber pressure relative to equilibrium [MPa], per corner.
    UpperChamberDp,
    /// Road height [m] `ahead` [m] of the (front) axle, per track: under the wheel as the
    /// tyre feels it (through its footprint), ahead the profile.
    RoadHeight {
        /// Distance ahead [m] (0: under the wheel).
        ahead: f64,
    },
    /// Road height rate under the wheel `v dz/dx` [m/s], per track, as the tyre feels it.
    RoadRate,
    /// Lateral acceleration of the driver manoeuvre a_y [m/s²].
    LateralAcc,
    /// Its change over the last control step `(a_y(t) − a_y(t − Δt))/Δt` [m/s³].
    LateralAccRate,
    /// The left struts' mean travel minus the right's [m].
    TravelDifference,
    /// Acting actuator force [N], per corner.
    ActingForce,
    /// Last actuator command [N], per corner.
    Command,
}

impl Quantity {
    /// Whether the left–right mirror image negates it (roll angles, rates and accelerations,
    /// the lateral acceleration and its rate, the travel difference).
    pub fn roll_signed(self) -> bool {
        matches!(
            self,
            Self::RollAcc
                | Self::RollRate
                | Self::Roll
                | Self::LateralAcc
                | Self::LateralAccRate
                | Self::TravelDifference
        )
    }

    /// Whether its corner index is a road track (left, right) rather than a strut.
    fn on_track(self) -> bool {
        matches!(self, Self::RoadHeight { .. } | Self::RoadRate)
    }

    /// Its unit as the entry names print it (the actuator's: of the scaled value).
    fn unit(self) -> &'static str {
        match self {
            Self::HeaveAcc | Self::LateralAcc => "m/s2",
            Self::RollAcc | Self::PitchAcc => "rad/s2",
            Self::HeaveRate | Self::WheelRate | Self::TravelRate | Self::RoadRate => "m/s",
            Self::RollRate | Self::PitchRate => "rad/s",
            Self::Heave
            | Self::WheelHeave
            | Self::Travel
            | Self::RoadHeight { .. }
            | Self::TravelDifference => "m",
            Self::Roll | Self::Pitch => "rad",
            Self::LowerChamberDp | Self::UpperChamberDp => "MPa",
            Self::LateralAccRate => "m/s3",
            Self::ActingForce | Self::Command => "-",
        }
    }

    /// Its words in an entry name, in a group of `group`.
    fn words(self, group: &GroupKind) -> &'static str {
        match (self, group) {
            // the full state's velocities are named by the coordinate they are the rate of
            (Self::HeaveRate, GroupKind::Velocity) => "body heave",
            (Self::RollRate, GroupKind::Velocity) => "roll",
            // the pressure group's entries are all chambers
            (Self::LowerChamberDp, GroupKind::Pressure) => "lower dp",
            (Self::UpperChamberDp, GroupKind::Pressure) => "upper dp",
            (Self::HeaveAcc, _) => "heave acc",
            (Self::RollAcc, _) => "roll acc",
            (Self::PitchAcc, _) => "pitch acc",
            (Self::HeaveRate, _) => "heave rate",
            (Self::RollRate, _) => "roll rate",
            (Self::PitchRate, _) => "pitch rate",
            (Self::Heave, _) => "body heave",
            (Self::Roll, _) => "roll",
            (Self::Pitch, _) => "pitch",
            (Self::WheelHeave | Self::WheelRate, _) => "wheel",
            (Self::Travel, _) => "travel",
            (Self::TravelRate, _) => "travel rate",
            (Self::LowerChamberDp, _) => "lower chamber dp",
            (Self::UpperChamberDp, _) => "upper chamber dp",
            (Self::RoadHeight { .. }, _) => "height",
            (Self::RoadRate, _) => "rate",
            (Self::LateralAcc, _) => "a_y",
            (Self::LateralAccRate, _) => "a_y rate",
            (Self::TravelDifference, _) => "travel difference",
            (Self::ActingForce, _) => "force",
            (Self::Command, _) => "command",
        }
    }
}

/// What a named group of entries holds (its name prefix).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GroupKind {
    /// Body accelerations, rates (and the full car's angles): `body`.
    Body,
    /// One strut's sensors, named by its corner.
    Corner,
    /// The full state's positions: `pos`.
    Position,
    /// The full state's velocities: `vel`.
    Velocity,
    /// The road under the wheels (full state): `road`.
    Road,
    /// The chamber pressures (full state): `pressure`.
    Pressure,
    /// `observation.lateral`: `lateral`.
    Lateral,
    /// `observation.actuator`: `actuator`.
    Actuator,
    /// One distance of `observation.preview` [m]: `preview {ahead} m`.
    Preview {
        /// Distance ahead [m].
        ahead: f64,
    },
}

/// A named run of entries.
#[derive(Clone, Debug, PartialEq)]
pub struct ObservationGroup {
    /// What it holds.
    pub kind: GroupKind,
    /// Its corner (a [`GroupKind::Corner`] group).
    pub corner: Option<usize>,
    /// Its entries, `start..start + len`.
    pub start: usize,
    /// Number of entries.
    pub len: usize,
    /// Control steps back its frame was observed (0: the current frame;
    /// `observation.history`).
    pub lag: usize,
}

/// One observation entry: `obs = clamp(quantity / scale, ±10)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObservationEntry {
    /// Index of its group in [`ObservationLayout::groups`].
    pub group: usize,
    /// Its corner (strut, left at the even indices) or, for road quantities, its track
    /// (0 left, 1 right).
    pub corner: Option<usize>,
    /// What it measures.
    pub quantity: Quantity,
    /// What the quantity is divided by (in its unit).
    pub scale: f64,
    /// The entry it is read from in the left–right mirror image.
    pub mirror: usize,
    /// The sign it is read with there (±1).
    pub mirror_sign: f32,
}

impl ObservationEntry {
    /// `1 / scale`: what a linear measurement model multiplies the quantity by (exactly the
    /// constants 10, 5, 1 and 0.1 of the scales 0.1, 0.2, 1 and 10).
    pub fn gain(&self) -> f64 {
        1.0 / self.scale
    }
}

/// The half car's corners as its entry names print them (also the road's tracks).
const HALF_CAR_CORNERS: [&str; 2] = ["left", "right"];
/// The full car's corners as its entry names print them, in corner order.
const FULL_CAR_CORNERS: [&str; 4] = ["front left", "front right", "rear left", "rear right"];

/// The observation layout of one environment.
#[derive(Clone, Debug, PartialEq)]
pub struct ObservationLayout {
    car: CarKind,
    groups: Vec<ObservationGroup>,
    entries: Vec<ObservationEntry>,
    names: Vec<String>,
}

impl ObservationLayout {
    /// The layout of `cfg` on a car of `car` (the full car: `sensors` only, refused before by
    /// [`EnvConfig::validate_for`]).
    pub fn new(cfg: &EnvConfig, car: CarKind) -> Self {
        use Quantity as Q;
        let corners = car.corners();
        let mut b = Builder::default();
        match (car, cfg.observation.mode) {
            (CarKind::FullCar, _) => {
                b.group(
                    GroupKind::Body,
                    None,
                    &[
                        (Q::HeaveAcc, None),
                        (Q::RollAcc, None),
                        (Q::PitchAcc, None),
                        (Q::HeaveRate, None),
                        (Q::RollRate, None),
                        (Q::PitchRate, None),
                        (Q::Roll, None),
                        (Q::Pitch, None),
                    ],
                );
                b.corner_groups(corners);
            }
            (CarKind::HalfCar, ObservationMode::Sensors) => {
                b.group(
                    GroupKind::Body,
                    None,
                    &[
                        (Q::HeaveAcc, None),
                        (Q::RollAcc, None),
                        (Q::HeaveRate, None),
                        (Q::RollRate, None),
                    ],
                );
                b.corner_groups(corners);
            }
            (CarKind::HalfCar, ObservationMode::FullState) => {
                let (l, r) = (Some(0), Some(1));
                b.group(
                    GroupKind::Position,
                    None,
                    &[
                        (Q::Heave, None),
                        (Q::Roll, None),
                        (Q::WheelHeave, l),
                        (Q::WheelHeave, r),
                    ],
                );
                b.group(
                    GroupKind::Velocity,
                    None,
                    &[
                        (Q::HeaveRate, None),
                        (Q::RollRate, None),
                        (Q::WheelRate, l),
                        (Q::WheelRate, r),
                    ],
                );
                let under = Q::RoadHeight { ahead: 0.0 };
                b.group(
                    GroupKind::Road,
                    None,
                    &[(under, l), (under, r), (Q::RoadRate, l), (Q::RoadRate, r)],
                );
                b.group(
                    GroupKind::Pressure,
                    None,
                    &[
                        (Q::LowerChamberDp, l),
                        (Q::UpperChamberDp, l),
                        (Q::LowerChamberDp, r),
                        (Q::UpperChamberDp, r),
                    ],
                );
            }
        }
        if cfg.observation.lateral {
            b.group(
                GroupKind::Lateral,
                None,
                &[
                    (Q::LateralAcc, None),
                    (Q::LateralAccRate, None),
                    (Q::Roll, None),
                    (Q::TravelDifference, None),
                ],
            );
        }
        if cfg.observation.actuator {
            let mut entries = Vec::new();
            for q in [Q::ActingForce, Q::Command] {
                entries.extend((0..corners).map(|c| (q, Some(c))));
            }
            b.group(GroupKind::Actuator, None, &entries);
        }
        for &ahead in &cfg.observation.preview {
            let h = Q::RoadHeight { ahead };
            b.group(
                GroupKind::Preview { ahead },
                None,
                &[(h, Some(0)), (h, Some(1))],
            );
        }
        b.finish(car, cfg.action.max_force)
            .with_history(cfg.observation.history, cfg.observation.history_stride)
    }

    /// The current frame followed by `history` copies of it, the `k`-th observed
    /// `k · stride` control steps back: its groups with their lag, each entry mirrored within
    /// its own frame, the names prefixed `(t-lag)`.
    fn with_history(mut self, history: usize, stride: usize) -> Self {
        let n = self.entries.len();
        let n_groups = self.groups.len();
        for k in 1..=history {
            let lag = k * stride;
            for g in 0..n_groups {
                let group = self.groups[g].clone();
                self.groups.push(ObservationGroup {
                    start: group.start + k * n,
                    lag,
                    ..group
                });
            }
            for i in 0..n {
                let e = self.entries[i];
                self.entries.push(ObservationEntry {
                    group: e.group + k * n_groups,
                    mirror: e.mirror + k * n,
                    ..e
                });
                let name = self.names[i].replacen(": ", &format!(" (t-{lag}): "), 1);
                self.names.push(name);
            }
        }
        self
    }

    /// Entries of one frame (the current one): the observation's length over
    /// `1 + observation.history`.
    pub fn frame_len(&self) -> usize {
        self.groups
            .iter()
            .filter(|g| g.lag == 0)
            .map(|g| g.len)
            .sum()
    }

    /// The car it is laid out for.
    pub fn car(&self) -> CarKind {
        self.car
    }

    /// Its named groups, in order.
    pub fn groups(&self) -> &[ObservationGroup] {
        &self.groups
    }

    /// Its entries, in observation order.
    pub fn entries(&self) -> &[ObservationEntry] {
        &self.entries
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether it has no entries (never: every layout has a body or state group).
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The entry names (with their scale and unit), in order: what policy files record.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The first entry of `quantity` at `corner` in the current frame, with its index (groups
    /// in order: the body's roll before the lateral group's).
    pub fn find(
        &self,
        quantity: Quantity,
        corner: Option<usize>,
    ) -> Option<(usize, &ObservationEntry)> {
        self.entries.iter().enumerate().find(|(_, e)| {
            self.groups[e.group].lag == 0 && e.quantity == quantity && e.corner == corner
        })
    }

    /// The entry of `quantity` at `corner` in the current frame's first group of kind `group`,
    /// with its index.
    pub fn find_in(
        &self,
        group: GroupKind,
        quantity: Quantity,
        corner: Option<usize>,
    ) -> Option<(usize, &ObservationEntry)> {
        self.entries.iter().enumerate().find(|(_, e)| {
            let g = &self.groups[e.group];
            g.lag == 0 && g.kind == group && e.quantity == quantity && e.corner == corner
        })
    }
}

/// Collects the groups, then derives scales, names and mirror partners.
#[derive(Default)]
struct Builder {
    groups: Vec<ObservationGroup>,
    entries: Vec<(usize, Quantity, Option<usize>)>,
}

impl Builder {
    fn group(
        &mut self,
        kind: GroupKind,
        corner: Option<usize>,
        entries: &[(Quantity, Option<usize>)],
    ) {
        let g = self.groups.len();
        self.groups.push(ObservationGroup {
            kind,
            corner,
            start: self.entries.len(),
            len: entries.len(),
            lag: 0,
        });
        self.entries
            .extend(entries.iter().map(|&(q, c)| (g, q, c.or(corner))));
    }

    /// One sensor group per corner: travel, its rate and the two chamber pressures.
    fn corner_groups(&mut self, corners: usize) {
        use Quantity as Q;
        for c in 0..corners {
            self.group(
                GroupKind::Corner,
                Some(c),
                &[
                    (Q::Travel, None),
                    (Q::TravelRate, None),
                    (Q::LowerChamberDp, None),
                    (Q::UpperChamberDp, None),
                ],
            );
        }
    }

    fn finish(self, car: CarKind, max_force: f64) -> ObservationLayout {
        let corner_names: &[&str] = match car {
            CarKind::HalfCar => &HALF_CAR_CORNERS,
            CarKind::FullCar => &FULL_CAR_CORNERS,
        };
        let side = |q: Quantity, c: usize| {
            if q.on_track() {
                HALF_CAR_CORNERS[c]
            } else {
                corner_names[c]
            }
        };
        let mut entries = Vec::with_capacity(self.entries.len());
        let mut names = Vec::with_capacity(self.entries.len());
        for (i, &(g, q, corner)) in self.entries.iter().enumerate() {
            let group = &self.groups[g];
            let scale = scale_of(q, max_force);
            // left and right swap (left at the even corners): within the group, or a corner
            // group's entry with the mirrored corner group's
            let partner = |&(g2, q2, c2): &(usize, Quantity, Option<usize>)| {
                let other = &self.groups[g2];
                let same_group = g2 == g || (group.corner.is_some() && other.kind == group.kind);
                same_group && q2 == q && c2.is_some() && c2 == corner.map(|c| c ^ 1)
            };
            let mirror = self.entries.iter().position(partner).unwrap_or(i);
            entries.push(ObservationEntry {
                group: g,
                corner,
                quantity: q,
                scale,
                mirror,
                mirror_sign: if q.roll_signed() { -1.0 } else { 1.0 },
            });
            let prefix = match group.kind {
                GroupKind::Body => "body".to_string(),
                GroupKind::Corner => group.corner.map_or("", |c| corner_names[c]).to_string(),
                GroupKind::Position => "pos".into(),
                GroupKind::Velocity => "vel".into(),
                GroupKind::Road => "road".into(),
                GroupKind::Pressure => "pressure".into(),
                GroupKind::Lateral => "lateral".into(),
                GroupKind::Actuator => "actuator".into(),
                GroupKind::Preview { ahead } => format!("preview {ahead} m"),
            };
            // a corner group's entries are named by the group; the others name their side
            let sided = match (corner, group.corner) {
                (Some(c), None) => format!("{} ", side(q, c)),
                _ => String::new(),
            };
            let scaled = match q {
                Quantity::ActingForce | Quantity::Command => " /Fmax".to_string(),
                _ if scale == 1.0 => String::new(),
                _ => format!(" /{scale}"),
            };
            names.push(format!(
                "{prefix}: {sided}{}{scaled} [{}]",
                q.words(&group.kind),
                q.unit()
            ));
        }
        ObservationLayout {
            car,
            groups: self.groups,
            entries,
            names,
        }
    }
}

/// The scale each quantity is observed at: accelerations /10, angles and positions /0.1,
/// the travel difference /0.2, actuator forces /`max_force` [N], rates and pressures [MPa]
/// as they are.
fn scale_of(q: Quantity, max_force: f64) -> f64 {
    use Quantity as Q;
    match q {
        Q::HeaveAcc | Q::RollAcc | Q::PitchAcc | Q::LateralAcc | Q::LateralAccRate => 10.0,
        Q::Heave | Q::Roll | Q::Pitch | Q::WheelHeave | Q::Travel | Q::RoadHeight { .. } => 0.1,
        Q::TravelDifference => 0.2,
        Q::ActingForce | Q::Command => max_force,
        Q::HeaveRate
        | Q::RollRate
        | Q::PitchRate
        | Q::WheelRate
        | Q::TravelRate
        | Q::RoadRate
        | Q::LowerChamberDp
        | Q::UpperChamberDp => 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gains_are_exactly_the_constants_the_models_spelled_out() {
        for (scale, gain) in [(0.1, 10.0), (0.2, 5.0), (1.0, 1.0), (10.0, 0.1)] {
            let e = ObservationEntry {
                group: 0,
                corner: None,
                quantity: Quantity::Roll,
                scale,
                mirror: 0,
                mirror_sign: -1.0,
            };
            assert_eq!(e.gain().to_bits(), f64::to_bits(gain), "{scale}");
        }
    }

    #[test]
    fn every_entry_of_a_full_car_mirrors_front_left_onto_front_right() {
        let set = ["observation.actuator=true", "observation.lateral=true"].map(String::from);
        let cfg = crate::env::env_config("FullCar-HisClassic-Active-v0", &set).unwrap();
        let l = ObservationLayout::new(&cfg, CarKind::FullCar);
        let (fl, _) = l.find(Quantity::Travel, Some(0)).unwrap();
        let (fr, _) = l.find(Quantity::Travel, Some(1)).unwrap();
        assert_eq!(l.entries()[fl].mirror, fr);
        assert_eq!(l.names()[fl], "front left: travel /0.1 [m]");
        for (i, e) in l.entries().iter().enumerate() {
            assert_eq!(l.entries()[e.mirror].mirror, i, "{}", l.names()[i]);
        }
    }
}
