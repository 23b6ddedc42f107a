//! Refitting the paper's coefficients from CFD or tank tables by linear least squares:
//!
//! - drag against velocity, `F = q·v|v| + l·v` (the form of Eq. 6 and 7), from
//!   `velocity_m_s,force_n`;
//! - the plate factor `f(A) = c0 + c1·A + c2·A²` (Eq. 9), from `plate_area_m2,drag_factor`;
//! - the added mass, `F_diff = M_A·a` (Table 3's method: the force difference between the
//!   accelerating and the steady run divided by the acceleration), from
//!   `acceleration_m_s2,force_difference_n`.
//!
//! Tables are CSV with `#` comment lines and a header naming exactly the columns above (in any
//! order). Least squares via the SVD (nalgebra) of the column-scaled design matrix; a fit whose
//! scaled condition number exceeds [`MAX_CONDITION`] (e.g. all velocities equal) is refused.

use nalgebra::{DMatrix, DVector};

use crate::mission::save::Edit;

/// Largest accepted condition number of the column-scaled design matrix.
pub const MAX_CONDITION: f64 = 1e8;

/// Significant digits of the coefficients written into a mission.
pub const WRITE_DIGITS: i32 = 6;

/// Why a table could not be read or fitted; names the file and the line or the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CoeffError {
    /// A bad header or row.
    #[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Table {
        /// The file.
        file: String,
        /// 1-based line, where one applies.
        line: Option<usize>,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// Fewer rows than coefficients.
    #[error("{file}: {rows} rows; fitting {what} needs at least {needed}")]
    TooFewPoints {
        /// The file.
        file: String,
        /// What is fitted.
        what: &'static str,
        /// Rows read.
        rows: usize,
        /// Rows needed.
        needed: usize,
    },
    /// The data cannot determine the coefficients.
    #[error("{file}: the {what} fit is ill-conditioned: {reason}")]
    IllConditioned {
        /// The file.
        file: String,
        /// What is fitted.
        what: &'static str,
        /// Why.
        reason: String,
    },
}

/// The physical range of a table column (inclusive) and its unit: CFD and tank figures of a
/// benthic lander, with room to spare. Values outside are refused on reading, so no fit sees
/// a number that overflows its squares (a velocity of 1e200) or stalls the SVD.
pub fn column_range(column: &str) -> Option<(f64, f64, &'static str)> {
    Some(match column {
        "velocity_m_s" => (-100.0, 100.0, "m/s"),
        "force_n" | "force_difference_n" => (-1e9, 1e9, "N"),
        "plate_area_m2" => (
            crate::mission::validate::MIN_PLATE_AREA_M2,
            crate::mission::validate::MAX_PLATE_AREA_M2,
            "m²",
        ),
        "drag_factor" => (0.0, 1000.0, "(dimensionless)"),
        "acceleration_m_s2" => (-100.0, 100.0, "m/s²"),
        _ => return None,
    })
}

/// Parses a numeric CSV table whose header names exactly `columns` (any order); returns the rows
/// with values in the order of `columns`, each within its [`column_range`]. `file` names it in
/// errors.
pub fn parse_table(text: &str, file: &str, columns: &[&str]) -> Result<Vec<Vec<f64>>, CoeffError> {
    let fail = |line: Option<usize>, message: String| CoeffError::Table {
        file: file.to_string(),
        line,
        message,
    };
    let rows = crate::input::csv_rows(text, "table").map_err(|(l, m)| fail(l, m))?;
    let echo = crate::input::echo;
    let expected = columns.join(",");
    let mut rows = rows.into_iter();
    let header = rows
        .next()
        .ok_or_else(|| fail(None, format!("no header: expected `{expected}`")))?;
    let header_line = header.line;
    let names: Vec<&str> = header.fields.iter().map(String::as_str).collect();
    let mut order = Vec::with_capacity(columns.len());
    for (i, n) in names.iter().enumerate() {
        if !columns.contains(n) {
            return Err(fail(
                Some(header_line),
                format!(
                    "unknown column {} `{}`: the columns are `{expected}`",
                    i + 1,
                    echo(n)
                ),
            ));
        }
        if names[..i].contains(n) {
            return Err(fail(
                Some(header_line),
                format!("column `{}` appears twice", echo(n)),
            ));
        }
    }
    for c in columns {
        let at = names.iter().position(|n| n == c).ok_or_else(|| {
            fail(
                Some(header_line),
                format!("missing column `{c}`: the columns are `{expected}`"),
            )
        })?;
        order.push(at);
    }
    let mut out = Vec::new();
    for row in rows {
        let line = row.line;
        let cells: Vec<&str> = row.fields.iter().map(String::as_str).collect();
        if cells.len() != names.len() {
            return Err(fail(
                Some(line),
                format!("{} fields, the header has {}", cells.len(), names.len()),
            ));
        }
        let mut values = Vec::with_capacity(columns.len());
        for (c, &at) in columns.iter().zip(&order) {
            let v = cells[at]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    fail(
                        Some(line),
                        format!(
                            "column `{c}` = `{}` is not a finite number",
                            echo(cells[at])
                        ),
                    )
                })?;
            if let Some((lo, hi, unit)) = column_range(c)
                && !(lo..=hi).contains(&v)
            {
                let fmt = crate::mission::validate::fmt_value;
                return Err(fail(
                    Some(line),
                    format!(
                        "column `{c}` = {}: must be from {} to {} {unit}",
                        fmt(v),
                        fmt(lo),
                        fmt(hi)
                    ),
                ));
            }
            values.push(v);
        }
        out.push(values);
    }
    Ok(out)
}

/// A linear least-squares fit `y ≈ X·c`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearFit {
    /// The coefficients, in the order of the design matrix's columns.
    pub coefficients: Vec<f64>,
    /// Coefficient of determination 1 − SS_res/SS_tot (SS_tot about the mean), dimensionless.
    pub r_squared: f64,
    /// Fitted values, in y's unit.
    pub fitted: Vec<f64>,
    /// Residuals y − fitted, in y's unit.
    pub residuals: Vec<f64>,
    /// Condition number of the column-scaled design matrix.
    pub condition_number: f64,
}

/// Solves `y ≈ X·c` by least squares via the SVD of the column-scaled X. `what` and `file` name
/// the fit in errors.
pub fn least_squares(
    x: &DMatrix<f64>,
    y: &DVector<f64>,
    what: &'static str,
    file: &str,
) -> Result<LinearFit, CoeffError> {
    let (n, p) = x.shape();
    if n < p {
        return Err(CoeffError::TooFewPoints {
            file: file.to_string(),
            what,
            rows: n,
            needed: p,
        });
    }
    let ill = |reason: String| CoeffError::IllConditioned {
        file: file.to_string(),
        what,
        reason,
    };
    let norms: Vec<f64> = x.column_iter().map(|c| c.norm()).collect();
    if let Some(k) = norms.iter().position(|v| v.is_nan() || *v <= 0.0) {
        return Err(ill(format!(
            "column {} of the model is zero for every row",
            k + 1
        )));
    }
    let mut scaled = x.clone();
    for (k, nk) in norms.iter().enumerate() {
        scaled.column_mut(k).unscale_mut(*nk);
    }
    let svd = scaled.svd(true, true);
    let (smin, smax) = svd
        .singular_values
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), s| {
            (lo.min(*s), hi.max(*s))
        });
    let condition_number = if smin > 0.0 {
        smax / smin
    } else {
        f64::INFINITY
    };
    if condition_number.is_nan() || condition_number > MAX_CONDITION {
        return Err(ill(format!(
            "condition number {condition_number:.3e} exceeds {MAX_CONDITION:.0e}; the rows do not \
             tell the coefficients apart (give more distinct values)"
        )));
    }
    let c_scaled = svd
        .solve(y, 0.0)
        .map_err(|e| ill(format!("the SVD solve failed: {e}")))?;
    let coefficients: Vec<f64> = c_scaled.iter().zip(&norms).map(|(c, nk)| c / nk).collect();
    if let Some(c) = coefficients.iter().find(|c| !c.is_finite()) {
        return Err(ill(format!("a coefficient came out as {c}")));
    }
    let fitted_v = x * DVector::from_column_slice(&coefficients);
    let fitted: Vec<f64> = fitted_v.iter().copied().collect();
    let residuals: Vec<f64> = y.iter().zip(&fitted).map(|(a, b)| a - b).collect();
    let mean = y.mean();
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = residuals.iter().map(|r| r * r).sum();
    let r_squared = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else if ss_res == 0.0 {
        1.0
    } else {
        0.0
    };
    Ok(LinearFit {
        coefficients,
        r_squared,
        fitted,
        residuals,
        condition_number,
    })
}

/// Drag against velocity, `F = quadratic·v|v| + linear·v` (Eq. 6/7 form).
#[derive(Debug, Clone, PartialEq)]
pub struct DragFit {
    /// Quadratic coefficient, N·s²/m².
    pub quadratic_n_s2_m2: f64,
    /// Linear coefficient, N·s/m.
    pub linear_n_s_m: f64,
    /// The underlying fit (residuals in N).
    pub fit: LinearFit,
    /// Velocities of the rows, m/s.
    pub velocity_m_s: Vec<f64>,
    /// Forces of the rows, N.
    pub force_n: Vec<f64>,
}

impl DragFit {
    /// The fitted drag at `velocity_m_s`, N.
    pub fn force_at_n(&self, velocity_m_s: f64) -> f64 {
        self.quadratic_n_s2_m2 * velocity_m_s * velocity_m_s.abs()
            + self.linear_n_s_m * velocity_m_s
    }
}

/// The columns of a drag table.
pub const DRAG_COLUMNS: [&str; 2] = ["velocity_m_s", "force_n"];
/// The columns of a plate-factor table.
pub const PLATE_COLUMNS: [&str; 2] = ["plate_area_m2", "drag_factor"];
/// The columns of an added-mass table.
pub const ADDED_MASS_COLUMNS: [&str; 2] = ["acceleration_m_s2", "force_difference_n"];

fn two_columns(rows: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    rows.iter().map(|r| (r[0], r[1])).unzip()
}

/// Fits the drag law to a `velocity_m_s,force_n` table (`text`, named `file`).
pub fn fit_drag(text: &str, file: &str) -> Result<DragFit, CoeffError> {
    let rows = parse_table(text, file, &DRAG_COLUMNS)?;
    let (v, f) = two_columns(&rows);
    let x = DMatrix::from_fn(
        v.len(),
        2,
        |i, k| if k == 0 { v[i] * v[i].abs() } else { v[i] },
    );
    let fit = least_squares(&x, &DVector::from_column_slice(&f), "drag", file)?;
    Ok(DragFit {
        quadratic_n_s2_m2: fit.coefficients[0],
        linear_n_s_m: fit.coefficients[1],
        fit,
        velocity_m_s: v,
        force_n: f,
    })
}

/// The plate-factor polynomial (Eq. 9) fitted to a table.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateFit {
    /// `[c0, c1, c2]` of f(A) = c0 + c1·A + c2·A², A in m².
    pub coefficients: [f64; 3],
    /// Smallest plate area in the table, m² (the fit's range starts here).
    pub area_min_m2: f64,
    /// Largest plate area in the table, m².
    pub area_max_m2: f64,
    /// The underlying fit (residuals dimensionless).
    pub fit: LinearFit,
    /// Plate areas of the rows, m².
    pub plate_area_m2: Vec<f64>,
    /// Drag factors of the rows.
    pub drag_factor: Vec<f64>,
}

/// Fits the plate factor to a `plate_area_m2,drag_factor` table.
pub fn fit_plate(text: &str, file: &str) -> Result<PlateFit, CoeffError> {
    let rows = parse_table(text, file, &PLATE_COLUMNS)?;
    let (a, f) = two_columns(&rows);
    if let Some(i) = a.iter().position(|v| *v <= 0.0) {
        return Err(CoeffError::Table {
            file: file.to_string(),
            line: None,
            message: format!(
                "row {} has plate_area_m2 = {}; plate areas must be > 0",
                i + 1,
                a[i]
            ),
        });
    }
    let x = DMatrix::from_fn(a.len(), 3, |i, k| a[i].powi(k as i32));
    let fit = least_squares(&x, &DVector::from_column_slice(&f), "plate-factor", file)?;
    let area_min_m2 = a.iter().copied().fold(f64::INFINITY, f64::min);
    let area_max_m2 = a.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Ok(PlateFit {
        coefficients: [
            fit.coefficients[0],
            fit.coefficients[1],
            fit.coefficients[2],
        ],
        area_min_m2,
        area_max_m2,
        fit,
        plate_area_m2: a,
        drag_factor: f,
    })
}

/// Added mass fitted to ramp runs, `F_diff = M_A·a` (Table 3's method).
#[derive(Debug, Clone, PartialEq)]
pub struct AddedMassFit {
    /// Added mass, kg.
    pub added_mass_kg: f64,
    /// The underlying fit (residuals in N).
    pub fit: LinearFit,
    /// Accelerations of the rows, m/s².
    pub acceleration_m_s2: Vec<f64>,
    /// Force differences of the rows, N.
    pub force_difference_n: Vec<f64>,
}

/// Fits the added mass to an `acceleration_m_s2,force_difference_n` table.
pub fn fit_added_mass(text: &str, file: &str) -> Result<AddedMassFit, CoeffError> {
    let rows = parse_table(text, file, &ADDED_MASS_COLUMNS)?;
    let (a, f) = two_columns(&rows);
    let x = DMatrix::from_column_slice(a.len(), 1, &a);
    let fit = least_squares(&x, &DVector::from_column_slice(&f), "added-mass", file)?;
    if fit.coefficients[0].is_nan() || fit.coefficients[0] < 0.0 {
        return Err(CoeffError::IllConditioned {
            file: file.to_string(),
            what: "added-mass",
            reason: format!(
                "the fitted added mass is {:.1} kg; it must be >= 0 (check the signs of the columns)",
                fit.coefficients[0]
            ),
        });
    }
    Ok(AddedMassFit {
        added_mass_kg: fit.coefficients[0],
        fit,
        acceleration_m_s2: a,
        force_difference_n: f,
    })
}

/// Which drag coefficients a drag fit replaces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DragTarget {
    /// The lander's (Eq. 6, `drag.lander_*`).
    #[default]
    Lander,
    /// One sphere's (Eq. 7, `drag.sphere_*`).
    Sphere,
}

fn rounded(x: f64) -> f64 {
    super::fit::round_significant(x, WRITE_DIGITS)
}

/// The mission edits that store a drag fit, each changed value annotated with `why`.
pub fn drag_edits(fit: &DragFit, target: DragTarget, why: &str) -> Vec<Edit> {
    let (q, l) = match target {
        DragTarget::Lander => ("drag.lander_quadratic_n_s2_m2", "drag.lander_linear_n_s_m"),
        DragTarget::Sphere => ("drag.sphere_quadratic_n_s2_m2", "drag.sphere_linear_n_s_m"),
    };
    vec![
        Edit::Float(q, rounded(fit.quadratic_n_s2_m2)),
        Edit::Note(q, why.to_string()),
        Edit::Float(l, rounded(fit.linear_n_s_m)),
        Edit::Note(l, why.to_string()),
    ]
}

/// The mission edits that store a plate-factor fit and the area range it covers.
pub fn plate_edits(fit: &PlateFit, why: &str) -> Vec<Edit> {
    vec![
        Edit::FloatArray(
            "drag.plate_factor",
            fit.coefficients.iter().map(|c| rounded(*c)).collect(),
        ),
        Edit::Note("drag.plate_factor", why.to_string()),
        Edit::Float("drag.plate_fit_min_m2", fit.area_min_m2),
        Edit::Note("drag.plate_fit_min_m2", why.to_string()),
        Edit::Float("drag.plate_fit_max_m2", fit.area_max_m2),
        Edit::Note("drag.plate_fit_max_m2", why.to_string()),
    ]
}

/// The mission edits that store an added-mass fit.
pub fn added_mass_edits(fit: &AddedMassFit, why: &str) -> Vec<Edit> {
    vec![
        Edit::Float("lander.added_mass_kg", rounded(fit.added_mass_kg)),
        Edit::Note("lander.added_mass_kg", why.to_string()),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn noise(seed: u64, n: usize, sd: f64) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| sd * ((0..12).map(|_| rng.random::<f64>()).sum::<f64>() - 6.0))
            .collect()
    }

    fn table(header: &str, rows: impl Iterator<Item = (f64, f64)>) -> String {
        let mut s = format!("# generated\n{header}\n");
        for (a, b) in rows {
            s.push_str(&format!("{a},{b}\n"));
        }
        s
    }

    #[test]
    fn drag_fit_recovers_known_coefficients_with_and_without_noise() {
        let v: Vec<f64> = (1..=12).map(|i| f64::from(i) * 0.1).collect();
        let exact = table(
            "velocity_m_s,force_n",
            v.iter().map(|&v| (v, 686.5 * v * v - 0.3 * v)),
        );
        let f = fit_drag(&exact, "d.csv").unwrap();
        assert!(
            (f.quadratic_n_s2_m2 - 686.5).abs() < 1e-9,
            "{}",
            f.quadratic_n_s2_m2
        );
        assert!((f.linear_n_s_m + 0.3).abs() < 1e-9, "{}", f.linear_n_s_m);
        assert!((f.fit.r_squared - 1.0).abs() < 1e-12);
        let e = noise(3, v.len(), 2.0);
        let noisy = table(
            "force_n,velocity_m_s",
            v.iter()
                .zip(&e)
                .map(|(&v, e)| (686.5 * v * v - 0.3 * v + e, v)),
        );
        let f = fit_drag(&noisy, "d.csv").unwrap();
        assert!(
            (f.quadratic_n_s2_m2 - 686.5).abs() < 10.0,
            "{}",
            f.quadratic_n_s2_m2
        );
        assert!(f.fit.r_squared > 0.999 && f.fit.r_squared < 1.0);
        let res: f64 = f.fit.residuals.iter().map(|r| r * r).sum::<f64>();
        assert!(res > 0.0);
    }

    #[test]
    fn plate_fit_recovers_eq_9() {
        let a: Vec<f64> = (0..9).map(|i| 0.8 + 0.05 * f64::from(i)).collect();
        let eq9 = |a: f64| 9.92 - 23.17 * a + 14.29 * a * a;
        let f = fit_plate(
            &table("plate_area_m2,drag_factor", a.iter().map(|&a| (a, eq9(a)))),
            "p.csv",
        )
        .unwrap();
        for (got, want) in f.coefficients.iter().zip([9.92, -23.17, 14.29]) {
            assert!((got - want).abs() < 1e-6, "{got} vs {want}");
        }
        assert_eq!((f.area_min_m2, f.area_max_m2), (a[0], a[8]));
        let e = noise(5, a.len(), 0.005);
        let f = fit_plate(
            &table(
                "plate_area_m2,drag_factor",
                a.iter().zip(&e).map(|(&a, e)| (a, eq9(a) + e)),
            ),
            "p.csv",
        )
        .unwrap();
        // The polynomial itself is recovered to the noise level over the fitted range.
        for &x in &a {
            let [c0, c1, c2] = f.coefficients;
            assert!((c0 + c1 * x + c2 * x * x - eq9(x)).abs() < 0.01);
        }
    }

    #[test]
    fn added_mass_fit_follows_table_3() {
        let rows = [(0.143, 4008.4), (0.173, 4138.2), (0.212, 4163.9)];
        let text = table(
            "acceleration_m_s2,force_difference_n",
            rows.iter().map(|(a, m)| (*a, a * m)),
        );
        let f = fit_added_mass(&text, "t3.csv").unwrap();
        // Through-origin least squares weights the runs by a²: between the runs' values.
        assert!(
            f.added_mass_kg > 4008.4 && f.added_mass_kg < 4163.9,
            "{}",
            f.added_mass_kg
        );
        let exact = table(
            "acceleration_m_s2,force_difference_n",
            [(0.1, 410.35), (0.2, 820.7)].into_iter(),
        );
        assert!((fit_added_mass(&exact, "x").unwrap().added_mass_kg - 4103.5).abs() < 1e-9);
    }

    #[test]
    fn bad_tables_and_degenerate_fits_are_refused() {
        let e = fit_drag("velocity_m_s,drag\n1,2\n", "d.csv").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("d.csv:1: unknown column 2 `drag`"),
            "{e}"
        );
        let e = fit_drag("velocity_m_s\n1\n", "d.csv").unwrap_err();
        assert!(e.to_string().contains("missing column `force_n`"), "{e}");
        let e = fit_drag("velocity_m_s,force_n\n1,2\n# c\n2,x\n", "d.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "d.csv:4: column `force_n` = `x` is not a finite number"
        );
        let e = fit_drag("velocity_m_s,force_n\n1,2\n", "d.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "d.csv: 1 rows; fitting drag needs at least 2"
        );
        let e = fit_drag("velocity_m_s,force_n\n1,2\n1,2.1\n1,2.2\n", "d.csv").unwrap_err();
        assert!(e.to_string().contains("ill-conditioned"), "{e}");
        let e = fit_plate("plate_area_m2,drag_factor\n1,1\n1,1\n1,1\n", "p.csv").unwrap_err();
        assert!(e.to_string().contains("ill-conditioned"), "{e}");
        let e = fit_added_mass("acceleration_m_s2,force_difference_n\n0,1\n0,2\n", "a.csv")
            .unwrap_err();
        assert!(e.to_string().contains("zero for every row"), "{e}");
        let e = fit_added_mass(
            "acceleration_m_s2,force_difference_n\n0.1,-1\n0.2,-2\n",
            "a.csv",
        )
        .unwrap_err();
        assert!(e.to_string().contains("must be >= 0"), "{e}");
        let e = fit_drag("# nothing\n", "d.csv").unwrap_err();
        assert!(e.to_string().contains("no header"), "{e}");
    }
}
