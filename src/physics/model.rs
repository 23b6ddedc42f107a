//! The physical model of one mission, built once: the mission's data, its water column and the
//! one choice of descent dynamics every prediction uses.
//!
//! Data flows one way: [`crate::mission`] is plain data and validation; this module reads a
//! `&Mission` and derives what the physics needs (the TEOS-10 density table, whether the
//! paper's closed forms hold). `assess`, `steady`, `simulate`, the ascent, the dive plan, the
//! sweep, the Monte Carlo and the optimiser all take a [`Model`], so they cannot disagree.

use std::sync::Arc;

use super::column::{self, DepthGrid, DiveHeave};
use super::lander::{Dynamics, Heave};
use super::water::{self, WaterColumn};
use crate::mission::{Design, Mission};

/// Which dynamics a mission's descent follows, chosen once in [`Model::new`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The paper's model (constant water density and buoyancies): closed-form net force and
    /// steady figures (Appendix B, Eq. 11).
    Paper,
    /// A net force that follows the water column and depth-dependent buoyancy
    /// ([`super::column`]): column integrals for the steady figures.
    Column,
}

impl Kind {
    /// The dynamics `mission` calls for: the paper's closed forms exactly when its water is
    /// constant and its buoyancies do not change ([`column::is_paper_model`]).
    fn of(mission: &Mission) -> Kind {
        if column::is_paper_model(mission) {
            Kind::Paper
        } else {
            Kind::Column
        }
    }
}

/// The model of a mission: cheap to clone (the density table is shared).
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    mission: Arc<Mission>,
    column: WaterColumn,
    kind: Kind,
}

impl Model {
    /// Builds the model of `mission` (a TEOS-10 mission computes its density table here, about
    /// one `gsw::rho` per 10 m of profile). A validated mission's profile always gives finite
    /// densities; one changed after validation may give NaN densities, which every check
    /// treats as a failure.
    pub fn new(mission: &Mission) -> Self {
        Model {
            mission: Arc::new(mission.clone()),
            column: water::column(mission),
            kind: Kind::of(mission),
        }
    }

    /// The model of `mission`, reusing this model's density table when `mission` has the same
    /// water (the calibration's trial missions differ only in drag and mass).
    pub fn with_mission(&self, mission: &Mission) -> Self {
        if mission.water == self.mission.water
            && mission.environment.water_density_kg_m3
                == self.mission.environment.water_density_kg_m3
        {
            Model {
                kind: Kind::of(mission),
                mission: Arc::new(mission.clone()),
                column: self.column.clone(),
            }
        } else {
            Model::new(mission)
        }
    }

    /// The mission this model was built from.
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// The water column.
    pub fn column(&self) -> &WaterColumn {
        &self.column
    }

    /// Which dynamics the descent follows.
    pub fn kind(&self) -> Kind {
        self.kind
    }

    /// A depth grid from the surface to `depth_m` in this model's water (for the column
    /// integrals, the dive plan and the Monte Carlo).
    pub fn grid(&self, depth_m: f64) -> DepthGrid {
        DepthGrid::new(&self.column, depth_m)
    }

    /// A depth grid through several depths in this model's water ([`DepthGrid::through`]),
    /// for integrals read off at each of them in one pass.
    pub fn grid_through(&self, stops_m: &[f64]) -> (DepthGrid, Vec<(usize, f64)>) {
        DepthGrid::through(&self.column, stops_m)
    }

    /// The descent dynamics of `design`: the heave equation (Eq. 3) with this model's net
    /// force.
    pub fn dynamics(&self, design: &Design) -> DescentDynamics {
        match self.kind {
            Kind::Paper => DescentDynamics::Paper(Heave::new(&self.mission, design)),
            Kind::Column => {
                DescentDynamics::Column(DiveHeave::new(&self.mission, design, self.column.clone()))
            }
        }
    }
}

/// The descent dynamics of one design ([`Model::dynamics`]).
#[derive(Debug, Clone, PartialEq)]
pub enum DescentDynamics {
    /// Constant net force (the paper).
    Paper(Heave),
    /// Net force following the water column.
    Column(DiveHeave),
}

impl Dynamics for DescentDynamics {
    #[inline]
    fn acceleration_m_s2(&self, depth_m: f64, velocity_m_s: f64) -> f64 {
        match self {
            DescentDynamics::Paper(h) => h.acceleration_m_s2(depth_m, velocity_m_s),
            DescentDynamics::Column(h) => h.acceleration_m_s2(depth_m, velocity_m_s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::{embedded, parse};

    const SEAWATER: &str = include_str!("../../missions/western-pacific-2021-seawater.toml");

    #[test]
    fn kind_is_chosen_once_from_the_mission() {
        assert_eq!(Model::new(&embedded()).kind(), Kind::Paper);
        let sea = parse(SEAWATER, "sea.toml").expect("shipped");
        let model = Model::new(&sea);
        assert_eq!(model.kind(), Kind::Column);
        assert!(!model.column().is_constant());
        assert!(matches!(
            model.dynamics(&sea.design),
            DescentDynamics::Column(_)
        ));
    }

    #[test]
    fn a_trial_mission_with_the_same_water_shares_the_table() {
        let sea = parse(SEAWATER, "sea.toml").expect("shipped");
        let model = Model::new(&sea);
        let mut trial = sea.clone();
        trial.drag.scale = 0.5;
        let t = model.with_mission(&trial);
        assert_eq!(t.mission().drag.scale, 0.5);
        match (model.column(), t.column()) {
            (WaterColumn::Table(a), WaterColumn::Table(b)) => assert!(Arc::ptr_eq(a, b)),
            other => panic!("expected two tables, got {other:?}"),
        }
        // Other water: a new column.
        trial.water.latitude_deg = 40.0;
        let other = model.with_mission(&trial);
        assert_ne!(other.column(), model.column());
    }
}
