//! The planner with what is on deck: when the mission has an `[inventory]`, the
//! Pareto picker and the design map's Pareto marks hold buildable designs, and ←→ on ballast
//! or plate step through the values the deck can build.

use super::state::{App, Field, Message, StationEntry};
use crate::deck::{self, budget, inventory, pareto};
use crate::mission::validate;
use crate::physics::Model;

impl App {
    /// Whether the mission lists what is on deck.
    pub fn has_inventory(&self) -> bool {
        self.mission.inventory.is_some()
    }

    /// Provides the buildable Pareto set at the current depth (exact by enumeration for the
    /// example inventory, a few ms) and says so on the message line.
    pub(super) fn recompute_buildable_pareto(&mut self) {
        let depth_m = self.mission.site.depth_m;
        let m = &self.model_mission;
        let result = (|| {
            let b = budget::check(&m.components).map_err(|e| e.to_string())?;
            let inv = m.inventory.as_ref().ok_or("no [inventory]")?;
            let stock = inv.check().map_err(|e| e.to_string())?;
            let model = Model::new(m);
            let ctx = pareto::Context::new(
                &model,
                &b,
                inv,
                m.ship.map(|s| s.safe_working_load_kg),
                depth_m,
            );
            pareto::pareto(&ctx, &stock).map_err(|e| e.to_string())
        })();
        match result {
            Ok(set) => {
                let n = set.points.len();
                self.set_pareto(set.points.iter().map(|p| p.point).collect(), depth_m);
                self.message = Some(Message {
                    text: format!("buildable Pareto set for {depth_m:.0} m: {n} designs"),
                    error: false,
                });
            }
            Err(e) => {
                self.message = Some(Message {
                    text: format!("no buildable Pareto set: {e}"),
                    error: true,
                });
            }
        }
    }

    /// The next buildable value of `field` (ballast or plate) in direction `dir`, as a design:
    /// ballast steps through the stack masses buildable on the current plate; plate steps
    /// through the plates on hand, the ballast moving to the nearest buildable with it. `None`
    /// without an inventory, for other fields, or at the end of the range.
    pub(super) fn buildable_step(&self, field: Field, dir: i8) -> Option<crate::mission::Design> {
        let m = &self.mission;
        let inv = m.inventory.as_ref()?;
        let stock = inv.check().ok()?;
        let space = inventory::space(inv, &stock, &m.search).ok()??;
        let d = m.design;
        let plates: Vec<usize> = {
            let mut p: Vec<usize> = space.options.iter().map(|&(p, _)| p).collect();
            p.sort_by(|&a, &b| space.plate_areas_m2[a].total_cmp(&space.plate_areas_m2[b]));
            p.dedup();
            p
        };
        let current_plate = plates.iter().copied().min_by(|&a, &b| {
            (space.plate_areas_m2[a] - d.plate_area_m2)
                .abs()
                .total_cmp(&(space.plate_areas_m2[b] - d.plate_area_m2).abs())
        })?;
        let pick = |values: &[f64], now: f64| -> Option<f64> {
            if dir > 0 {
                values
                    .iter()
                    .copied()
                    .filter(|&v| v > now + 1e-9)
                    .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.min(v))))
            } else {
                values
                    .iter()
                    .copied()
                    .filter(|&v| v < now - 1e-9)
                    .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.max(v))))
            }
        };
        match field {
            Field::Ballast => {
                let ballasts = space.ballasts_with_plate(current_plate);
                let b = pick(&ballasts, d.ballast_kg)?;
                Some(crate::mission::Design {
                    ballast_kg: b,
                    plate_area_m2: space.plate_areas_m2[current_plate],
                    ..d
                })
            }
            Field::Plate => {
                let areas: Vec<f64> = plates.iter().map(|&p| space.plate_areas_m2[p]).collect();
                let a = pick(&areas, d.plate_area_m2)?;
                let p = *plates.iter().find(|&&p| space.plate_areas_m2[p] == a)?;
                let ballasts = space.ballasts_with_plate(p);
                let b = ballasts.iter().copied().min_by(|x, y| {
                    (x - d.ballast_kg)
                        .abs()
                        .total_cmp(&(y - d.ballast_kg).abs())
                })?;
                Some(crate::mission::Design {
                    ballast_kg: b,
                    plate_area_m2: a,
                    ..d
                })
            }
            _ => None,
        }
    }

    /// Applies a buildable step of `field` (see [`App::buildable_step`]); says why not if it
    /// cannot.
    pub(super) fn step_buildable(&mut self, field: Field, dir: i8) {
        match self.buildable_step(field, dir) {
            Some(design) => match validate::design_in_mission("", &self.mission, &design) {
                Ok(()) => {
                    self.mission.design = design;
                    self.recompute();
                }
                Err(e) => self.error(format!("not changed: {e}")),
            },
            None => self.error(format!(
                "not changed: no buildable {} {} this one with the inventory",
                field.label().to_lowercase(),
                if dir > 0 { "above" } else { "below" }
            )),
        }
    }

    /// The current design's loading list in one short line (`plate 0.96 m2 + 13×25 kg ...`),
    /// or why the deck cannot build it; `None` without an inventory.
    pub fn loading_summary(&self) -> Option<String> {
        let inv = self.mission.inventory.as_ref()?;
        Some(
            match deck::loading_of(&self.mission, &self.mission.design) {
                Ok(l) => l
                    .lines(inv, "spheres")
                    .iter()
                    .skip(1)
                    .map(|l| format!("{}×{}", l.count, l.item))
                    .collect::<Vec<_>>()
                    .join(" + "),
                Err(_) => "not buildable from the inventory".to_string(),
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::app::{Action, Options, Step};

    fn app() -> App {
        let m = crate::load::parse(deck::EMBEDDED_DECK, "deck").unwrap();
        let source = crate::mission::load::Source {
            path: None,
            text: deck::EMBEDDED_DECK.to_string(),
        };
        App::new(m, source, Ok(Vec::new()), Options::default())
    }

    #[test]
    fn arrows_step_through_buildable_ballast_and_plates() {
        let mut a = app();
        a.field = Field::Ballast;
        a.update(Action::Adjust(1, Step::Normal));
        assert_eq!(a.mission.design.ballast_kg, 397.0);
        a.update(Action::Adjust(-1, Step::Normal));
        a.update(Action::Adjust(-1, Step::Normal));
        assert_eq!(a.mission.design.ballast_kg, 387.0);
        a.field = Field::Plate;
        a.update(Action::Adjust(1, Step::Normal));
        assert_eq!(a.mission.design.plate_area_m2, 1.1);
        assert!(deck::loading_of(&a.mission, &a.mission.design).is_ok());
        assert!(a.loading_summary().unwrap().contains("plate 1.10 m2"));
    }

    #[test]
    fn the_picker_holds_buildable_designs() {
        let mut a = app();
        a.recompute_pareto();
        let set = a.pareto.as_ref().expect("a set");
        assert!(set.points.len() > 100);
        for p in &set.points {
            assert!(
                deck::loading_of(&a.mission, &p.design).is_ok(),
                "{:?}",
                p.design
            );
        }
    }
}

impl App {
    /// Sets the cruise's stations from a plan (`lander tui --stations`).
    pub fn set_stations(&mut self, plan: &crate::deck::cruise::Cruise) {
        self.stations = plan
            .stations
            .iter()
            .map(|s| StationEntry {
                name: s.name.clone(),
                depth_m: s.depth_m,
                design: s.design,
            })
            .collect();
    }

    /// Handles `action` when it concerns the station list; `true` if it did.
    pub(super) fn station_update(&mut self, action: super::Action) -> bool {
        use super::Action;
        use super::state::Mode;
        match (&self.mode, action) {
            (Mode::Normal, Action::OpenStations) => {
                if self.stations.is_empty() {
                    self.error(
                        "no station list: start with `lander tui MISSION --stations FILE.csv`",
                    );
                } else {
                    self.mode = Mode::Stations { cursor: 0 };
                }
                true
            }
            (Mode::Stations { cursor }, Action::Up) => {
                self.mode = Mode::Stations {
                    cursor: cursor.saturating_sub(1),
                };
                true
            }
            (Mode::Stations { cursor }, Action::Down) => {
                let last = self.stations.len().saturating_sub(1);
                self.mode = Mode::Stations {
                    cursor: (cursor + 1).min(last),
                };
                true
            }
            (Mode::Stations { cursor }, Action::Pick) => {
                let cursor = *cursor;
                self.mode = Mode::Normal;
                self.load_station(cursor);
                true
            }
            // Ctrl+C still quits; any other key closes the list.
            (Mode::Stations { .. }, Action::Interrupt) => false,
            (Mode::Stations { .. }, _) => {
                self.mode = Mode::Normal;
                true
            }
            _ => false,
        }
    }

    /// Loads station `i`: its depth and the design planned for it, then the buildable Pareto
    /// set at that depth.
    pub(super) fn load_station(&mut self, i: usize) {
        let Some(s) = self.stations.get(i).cloned() else {
            return;
        };
        if let Err(e) = crate::mission::dive::covers_depth("depth_m", &self.mission, s.depth_m) {
            self.error(format!("station {}: {e}", s.name));
            return;
        }
        self.mission.site.depth_m = s.depth_m;
        if let Some(d) = s.design {
            self.mission.design = d;
        }
        self.recompute();
        self.recompute_pareto();
        self.info(match s.design {
            Some(_) => format!(
                "station {} loaded: {:.0} m and its planned design",
                s.name, s.depth_m
            ),
            None => format!(
                "station {} loaded: {:.0} m; the deck cannot load a design for it",
                s.name, s.depth_m
            ),
        });
    }
}

#[cfg(test)]
mod station_tests {
    use super::*;
    use crate::tui::app::{Action, Mode};

    #[test]
    fn o_opens_the_list_and_enter_loads_a_station() {
        let m = crate::load::parse(deck::EMBEDDED_DECK, "deck").unwrap();
        let text = "name,latitude,longitude,depth_m\nA,16.9,134.8,5133\nB,17.0,134.9,3200\n";
        let list = crate::deck::stations::parse(text, "s.csv").unwrap();
        let options = crate::deck::cruise::Options {
            samples: 0,
            seed: 1,
            threads: 1,
            start_unix_s: None,
        };
        let plan = crate::deck::cruise::plan_cruise(&m, &list, &options).unwrap();
        let source = crate::mission::load::Source {
            path: None,
            text: deck::EMBEDDED_DECK.into(),
        };
        let mut a = App::new(
            m,
            source,
            Ok(Vec::new()),
            crate::tui::app::Options::default(),
        );
        a.update(Action::OpenStations);
        assert!(a.message.as_ref().is_some_and(|m| m.error), "no list yet");
        a.set_stations(&plan);
        a.update(Action::OpenStations);
        assert_eq!(a.mode, Mode::Stations { cursor: 0 });
        a.update(Action::Down);
        a.update(Action::Down);
        assert_eq!(a.mode, Mode::Stations { cursor: 1 });
        a.update(Action::Pick);
        assert_eq!(a.mode, Mode::Normal);
        assert_eq!(a.mission.site.depth_m, 3200.0);
        assert_eq!(Some(a.mission.design), plan.stations[1].design);
        assert!(a.pareto.is_some());
        a.update(Action::OpenStations);
        a.update(Action::Quit);
        assert_eq!(a.mode, Mode::Normal, "q closes the list");
        assert!(!a.should_quit());
    }
}
