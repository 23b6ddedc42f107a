//! The Pareto set of buildable designs: exact by enumeration when the space is small (at most
//! [`EXACT_LIMIT`] designs), NSGA-II over the piece counts when it is not. Objectives and
//! constraints as in [`crate::optimize::problem`] (descent time and subsidence, both minimised;
//! sinks, time and subsidence limits), plus the deck's design-dependent checks: the crane's
//! load and the lift at the surface after release. Pure.

use serde::Serialize;

use super::budget::{self, Budget};
use super::checks;
use super::inventory::{self, Buildable, Inventory, Loading, SpaceError, Stock};
use crate::mission::{Design, Mission};
use crate::optimize::ParetoPoint;
use crate::optimize::nsga2::{self, Problem, Variable};
use crate::physics;

/// Largest space enumerated exactly, designs.
pub const EXACT_LIMIT: usize = 50_000;

/// How the set was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Every buildable design evaluated.
    Exact,
    /// NSGA-II over the piece counts (the space is too large to enumerate).
    Nsga2,
}

/// One buildable design of the set with its figures and its pieces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BuildablePoint {
    /// Design and objectives.
    pub point: ParetoPoint,
    /// The pieces that make it.
    pub loading: Loading,
}

/// The buildable Pareto set at one depth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BuildableSet {
    /// Feasible non-dominated designs, ascending descent time.
    pub points: Vec<BuildablePoint>,
    /// Buildable designs in the space (0 when it was not enumerated).
    pub designs: usize,
    /// How it was found.
    pub method: Method,
}

/// What an evaluation needs: the mission (its site depth is not used), the budget, the
/// inventory, the crane's limit and the depth.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    /// The mission (limits, search space).
    pub mission: &'a Mission,
    /// Its physical model.
    pub model: &'a physics::Model,
    /// Its buoyancy budget.
    pub budget: &'a Budget,
    /// Its inventory.
    pub inventory: &'a Inventory,
    /// `[ship] safe_working_load_kg`.
    pub safe_working_load_kg: Option<f64>,
    /// Seabed depth, m.
    pub depth_m: f64,
    /// Water density at the surface, kg/m³.
    pub surface_density_kg_m3: f64,
}

impl<'a> Context<'a> {
    /// The context for `model`'s mission at `depth_m`.
    pub fn new(
        model: &'a physics::Model,
        budget: &'a Budget,
        inventory: &'a Inventory,
        safe_working_load_kg: Option<f64>,
        depth_m: f64,
    ) -> Self {
        Context {
            mission: model.mission(),
            model,
            budget,
            inventory,
            safe_working_load_kg,
            depth_m,
            surface_density_kg_m3: model.column().density_kg_m3(0.0),
        }
    }

    /// Objectives (T h, D mm) and violations (sinks kg, time, subsidence, crane kg, lift kg),
    /// each violation 0 exactly when its check passes.
    pub fn evaluate(&self, design: &Design) -> ([f64; 2], [f64; 5]) {
        let m = self.mission;
        let s = physics::steady(self.model, design, self.depth_m);
        let air = budget::weight_in_air_kg(self.budget, design.spheres, design.ballast_kg);
        let crane = self
            .safe_working_load_kg
            .map_or(0.0, |swl| (air - swl).max(0.0));
        let lift = checks::surface_lift_kg(m, self.budget, design, self.surface_density_kg_m3);
        let lift_v = if lift > 0.0 {
            0.0
        } else {
            (-lift).max(f64::MIN_POSITIVE)
        };
        match (s.descent_time_h, s.subsidence_mm) {
            (Some(t), Some(d)) if s.net_weight_kg > 0.0 => {
                let g2 = (t / m.limits.max_descent_time_h - 1.0).max(0.0);
                let g3 = (d / m.limits.max_subsidence_mm - 1.0).max(0.0);
                ([t, d], [0.0, g2, g3, crane, lift_v])
            }
            _ => (
                [f64::INFINITY; 2],
                [
                    (-s.net_weight_kg).max(f64::MIN_POSITIVE),
                    1.0,
                    0.0,
                    crane,
                    lift_v,
                ],
            ),
        }
    }

    /// The set's point for a buildable design, `None` if any check fails.
    pub fn point(&self, b: &Buildable) -> Option<BuildablePoint> {
        let ([t, d], g) = self.evaluate(&b.design);
        if g.iter().any(|&v| v != 0.0) {
            return None;
        }
        let v = physics::steady(self.model, &b.design, self.depth_m).terminal_velocity_m_s?;
        Some(BuildablePoint {
            point: ParetoPoint {
                design: b.design,
                terminal_velocity_m_s: v,
                descent_time_h: t,
                subsidence_mm: d,
            },
            loading: b.loading.clone(),
        })
    }
}

/// Keeps the non-dominated points (both objectives minimised), ascending descent time; among
/// equal objectives the first (fewest pieces, then lightest) stays.
pub fn non_dominated(mut points: Vec<BuildablePoint>) -> Vec<BuildablePoint> {
    points.sort_by(|a, b| {
        a.point
            .descent_time_h
            .total_cmp(&b.point.descent_time_h)
            .then(a.point.subsidence_mm.total_cmp(&b.point.subsidence_mm))
            .then(a.loading.pieces().cmp(&b.loading.pieces()))
            .then(
                a.point
                    .design
                    .ballast_kg
                    .total_cmp(&b.point.design.ballast_kg),
            )
    });
    let mut best = f64::INFINITY;
    points.retain(|p| {
        if p.point.subsidence_mm < best {
            best = p.point.subsidence_mm;
            true
        } else {
            false
        }
    });
    points
}

/// The buildable Pareto set of `stock` at the context's depth.
pub fn pareto(ctx: &Context, stock: &Stock) -> Result<BuildableSet, SpaceError> {
    let space = inventory::space(ctx.inventory, stock, &ctx.mission.search)?;
    match space {
        Some(space) if space.len() <= EXACT_LIMIT => {
            let points = space.designs().filter_map(|b| ctx.point(&b)).collect();
            Ok(BuildableSet {
                points: non_dominated(points),
                designs: space.len(),
                method: Method::Exact,
            })
        }
        _ => Ok(BuildableSet {
            points: search(ctx, stock),
            designs: 0,
            method: Method::Nsga2,
        }),
    }
}

/// The NSGA-II problem over piece counts: x = (spheres, plate kind, pieces of each weight kind).
struct PiecesProblem<'a, 'b> {
    ctx: &'b Context<'a>,
    variables: Vec<Variable>,
}

impl PiecesProblem<'_, '_> {
    fn build(&self, x: &[f64]) -> Buildable {
        let inv = self.ctx.inventory;
        let spheres = x[0].round().max(0.0) as u32;
        let plate = (x[1].round().max(0.0) as usize).min(inv.plates.len().saturating_sub(1));
        let weights: Vec<u32> = x[2..].iter().map(|v| v.round().max(0.0) as u32).collect();
        let ballast = inv.plates.get(plate).map_or(0.0, |p| p.mass_kg)
            + weights
                .iter()
                .zip(&inv.weights)
                .map(|(&n, w)| f64::from(n) * w.mass_kg)
                .sum::<f64>();
        Buildable {
            design: Design {
                spheres,
                ballast_kg: ballast,
                plate_area_m2: inv.plates.get(plate).map_or(0.0, |p| p.area_m2),
            },
            loading: Loading {
                spheres,
                plate,
                weights,
            },
        }
    }
}

impl Problem for PiecesProblem<'_, '_> {
    fn variables(&self) -> &[Variable] {
        &self.variables
    }
    fn objectives(&self) -> usize {
        2
    }
    fn constraints(&self) -> usize {
        6
    }
    fn evaluate(&self, x: &[f64], objectives: &mut [f64], violations: &mut [f64]) {
        let b = self.build(x);
        let s = &self.ctx.mission.search;
        let (f, g) = self.ctx.evaluate(&b.design);
        objectives.copy_from_slice(&f);
        violations[..5].copy_from_slice(&g);
        let d = &b.design;
        let out = (s.ballast_min_kg - d.ballast_kg).max(0.0)
            + (d.ballast_kg - s.ballast_max_kg).max(0.0)
            + (s.plate_area_min_m2 - d.plate_area_m2).max(0.0)
            + (d.plate_area_m2 - s.plate_area_max_m2).max(0.0);
        violations[5] = out;
    }
}

fn search(ctx: &Context, stock: &Stock) -> Vec<BuildablePoint> {
    let s = &ctx.mission.search;
    let hi_spheres = s.spheres_max.min(stock.spheres).max(s.spheres_min);
    let plates = stock.plates.len().max(1);
    let mut variables = vec![
        Variable::integer(f64::from(s.spheres_min), f64::from(hi_spheres)),
        Variable::integer(0.0, (plates - 1) as f64),
    ];
    variables.extend(
        stock
            .weights
            .iter()
            .map(|&n| Variable::integer(0.0, f64::from(n))),
    );
    let problem = PiecesProblem { ctx, variables };
    let settings = crate::optimize::settings_of(ctx.mission);
    let Ok(outcome) = nsga2::run(&problem, &settings, |_| {}) else {
        return Vec::new();
    };
    let points = outcome
        .front
        .iter()
        .map(|sol| problem.build(&sol.x))
        .filter(|b| b.loading.take_from(stock).is_some())
        .filter_map(|b| ctx.point(&b))
        .collect();
    non_dominated(points)
}

/// Picks a design from a set: the one nearest `target_descent_time_h` if given, else the knee
/// ([`crate::optimize::decision::knee`]).
pub fn choose(set: &BuildableSet, target_descent_time_h: Option<f64>) -> Option<usize> {
    let points: Vec<ParetoPoint> = set.points.iter().map(|p| p.point).collect();
    match target_descent_time_h {
        Some(t) => crate::optimize::decision::nearest_time(&points, t, 1)
            .first()
            .copied(),
        None => crate::optimize::decision::knee(&points),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nsga2_over_piece_counts_finds_only_buildable_feasible_designs_of_the_exact_set() {
        let m = crate::load::parse(crate::deck::EMBEDDED_DECK, "deck").unwrap();
        let b = budget::check(&m.components).unwrap();
        let inv = m.inventory.clone().unwrap();
        let stock = inv.check().unwrap();
        let model = physics::Model::new(&m);
        let ctx = Context::new(
            &model,
            &b,
            &inv,
            m.ship.map(|s| s.safe_working_load_kg),
            5133.0,
        );
        let exact = pareto(&ctx, &stock).unwrap();
        assert_eq!(exact.method, Method::Exact);
        assert!(exact.points.len() > 100);
        for w in exact.points.windows(2) {
            assert!(w[0].point.descent_time_h <= w[1].point.descent_time_h);
            assert!(w[0].point.subsidence_mm > w[1].point.subsidence_mm);
        }
        let found = search(&ctx, &stock);
        assert!(!found.is_empty());
        for p in &found {
            assert!(p.loading.take_from(&stock).is_some());
            // Nothing NSGA-II finds beats the exact set: each is dominated by or equal to one of it.
            assert!(
                exact
                    .points
                    .iter()
                    .any(|e| e.point.descent_time_h <= p.point.descent_time_h + 1e-12
                        && e.point.subsidence_mm <= p.point.subsidence_mm + 1e-12)
            );
        }
        let knee = choose(&exact, None).unwrap();
        assert!(knee > 0 && knee + 1 < exact.points.len());
    }
}
