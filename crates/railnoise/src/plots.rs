//! SVG plots of band spectra (plotters, SVG backend; text uses plotters' built-in metrics).

use std::path::Path;

use plotters::prelude::*;

/// One curve: name and levels per band.
pub struct Curve<'a> {
    /// Legend label.
    pub name: &'a str,
    /// Levels, dB (non-finite values are skipped).
    pub levels: &'a [f64],
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(0, 0, 0),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

/// The top of a level axis [lo, hi] raised so the legend of `entries` lines fits above every
/// curve (plotters draws about 20 px a line in a 500 px chart), in steps of `step` dB: the
/// legend then sits in the upper right corner over no data.
fn with_legend_headroom(lo: f64, hi: f64, entries: usize, step: f64) -> f64 {
    let f = (0.05 * entries as f64 + 0.05).min(0.6);
    let top = hi + (hi - lo) * f / (1.0 - f);
    (top / step).ceil() * step
}

fn plot_err(path: &Path, e: impl std::fmt::Display) -> String {
    format!("{}: {e}", path.display())
}

/// Nominal octave centres (…, 0.5, 1, 2, …, 31.5, 63, …, 16 000, 31 500, … Hz) within
/// `[f0, f1]`: one tick an octave keeps the labels apart at any range (every 1/3-octave
/// centre made "900" and "1000" run together).
pub fn octave_ticks(f0: f64, f1: f64) -> Vec<f64> {
    let mut ticks = Vec::new();
    if f0.is_finite() && f1.is_finite() && f0 > 0.0 && f1 > f0 {
        // octave x has its centre near 1000·2^x
        let lo = ((f0 / 1000.0).log2().floor() as i32 - 1).clamp(-60, 60);
        let hi = ((f1 / 1000.0).log2().ceil() as i32 + 1).clamp(-60, 60);
        ticks.extend(
            (lo..=hi)
                .map(|x| {
                    railnoise_core::Band::new(railnoise_core::BandFraction::Octave, x).nominal_hz
                })
                .filter(|f| *f >= f0 && *f <= f1),
        );
    }
    if ticks.len() >= 2 {
        ticks
    } else {
        vec![f0, f1]
    }
}

/// "125", "1k", "31.5", "1.25k", "0.315", "3.15" (three significant digits, trailing zeros
/// dropped; kHz from 1 kHz).
pub fn hz_label(f: f64) -> String {
    if f >= 1000.0 {
        format!("{}k", three_digits(f / 1000.0))
    } else {
        three_digits(f)
    }
}

/// `v` to three significant digits, trailing zeros dropped ("1.25", "0.315", "800").
fn three_digits(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decade = v.abs().log10().floor() as i32;
    let precision = (2 - decade).clamp(0, 17) as usize;
    let s = format!("{v:.precision$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Level spectra against band centre on a logarithmic frequency axis.
pub fn spectra_svg(
    path: &Path,
    title: &str,
    y_label: &str,
    bands_hz: &[f64],
    curves: &[Curve<'_>],
) -> Result<(), String> {
    let finite = curves
        .iter()
        .flat_map(|c| c.levels.iter().copied())
        .filter(|x| x.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let (lo, hi) = if lo.is_finite() {
        let lo = (lo / 10.0).floor() * 10.0;
        (lo, with_legend_headroom(lo, hi, curves.len(), 5.0))
    } else {
        (0.0, 100.0)
    };
    let f0 = bands_hz.first().copied().unwrap_or(100.0) / 1.2;
    let f1 = bands_hz.last().copied().unwrap_or(5000.0) * 1.2;
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(
            (f0..f1).log_scale().with_key_points(octave_ticks(f0, f1)),
            lo..hi,
        )
        .map_err(|e| plot_err(path, e))?;
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .x_label_formatter(&|x| hz_label(*x))
        .x_desc("frequency, Hz")
        .y_desc(y_label)
        .draw()
        .map_err(|e| plot_err(path, e))?;
    for (i, c) in curves.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let pts: Vec<(f64, f64)> = bands_hz
            .iter()
            .zip(c.levels)
            .filter(|(_, l)| l.is_finite())
            .map(|(f, l)| (*f, *l))
            .collect();
        chart
            .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
            .map_err(|e| plot_err(path, e))?
            .label(c.name.trim_end_matches("_db"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        chart
            .draw_series(pts.iter().map(|p| Circle::new(*p, 3, colour.filled())))
            .map_err(|e| plot_err(path, e))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| plot_err(path, e))?;
    root.present().map_err(|e| plot_err(path, e))
}

/// Stacked bars of each component's share (%) of the band energy, per band.
pub fn shares_svg(
    path: &Path,
    title: &str,
    labels: &[String],
    names: &[&str],
    shares: &[Vec<f64>],
) -> Result<(), String> {
    let n = labels.len();
    // shares[component][band]: one row per name, one value per band label
    if shares.len() != names.len() || shares.iter().any(|r| r.len() != n) {
        return Err(format!(
            "{}: the share table is {} rows of {:?} values, expected {} rows (one per component) \
             of {n} (one per band)",
            path.display(),
            shares.len(),
            shares.iter().map(Vec::len).collect::<Vec<_>>(),
            names.len()
        ));
    }
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        // Headroom above 100 % holds the legend clear of the bars.
        .build_cartesian_2d(-0.5f64..n as f64 - 0.5, 0f64..130f64)
        .map_err(|e| plot_err(path, e))?;
    let labels_owned = labels.to_vec();
    chart
        .configure_mesh()
        .x_labels(n)
        .light_line_style(WHITE)
        .x_label_formatter(&move |x| {
            let i = x.round();
            if i >= 0.0 && (x - i).abs() < 1e-6 {
                labels_owned.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|y| {
            if *y <= 100.0 + 1e-9 {
                format!("{y:.0}")
            } else {
                String::new()
            }
        })
        .x_desc("band, Hz")
        .y_desc("share of band energy, %")
        .draw()
        .map_err(|e| plot_err(path, e))?;
    let mut base = vec![0.0; n];
    for (c, (name, share)) in names.iter().zip(shares).enumerate() {
        let colour = COLOURS[c % COLOURS.len()];
        let rects: Vec<Rectangle<(f64, f64)>> = (0..n)
            .map(|i| {
                let r = Rectangle::new(
                    [
                        (i as f64 - 0.4, base[i]),
                        (i as f64 + 0.4, base[i] + share[i]),
                    ],
                    colour.filled(),
                );
                base[i] += share[i];
                r
            })
            .collect();
        chart
            .draw_series(rects)
            .map_err(|e| plot_err(path, e))?
            .label(*name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], colour.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| plot_err(path, e))?;
    root.present().map_err(|e| plot_err(path, e))
}

/// One curve of a polar plot: levels (dB) at angles (degrees from +y towards +z).
pub struct PolarCurve<'a> {
    /// Legend label.
    pub name: &'a str,
    /// Angles, degrees.
    pub angles_deg: &'a [f64],
    /// Levels, dB.
    pub levels: &'a [f64],
}

/// Directivity on a half circle (0–180°): radius = level above the lowest ring, rings every
/// 5 dB, spokes every 30°. Angles are measured from the horizontal field side (+y, right)
/// towards up (+z).
pub fn polar_svg(path: &Path, title: &str, curves: &[PolarCurve<'_>]) -> Result<(), String> {
    let finite = curves
        .iter()
        .flat_map(|c| c.levels.iter().copied())
        .filter(|x| x.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let (lo, hi) = if lo.is_finite() {
        let hi = (hi / 5.0).ceil() * 5.0;
        let lo = ((lo / 5.0).floor() * 5.0 - 5.0)
            .max(hi - 40.0)
            .min(hi - 10.0);
        (lo, hi)
    } else {
        (0.0, 10.0)
    };
    let span = hi - lo;
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(20)
        .build_cartesian_2d(-1.25f64..1.25f64, -0.12f64..1.25f64)
        .map_err(|e| plot_err(path, e))?;
    let grey = RGBColor(190, 190, 190);
    let to_xy = |a_deg: f64, r: f64| (r * a_deg.to_radians().cos(), r * a_deg.to_radians().sin());
    // Rings every 5 dB, labelled on the right-hand baseline.
    let mut ring = lo;
    while ring <= hi + 1e-9 {
        let r = (ring - lo) / span;
        let pts: Vec<(f64, f64)> = (0..=90).map(|i| to_xy(2.0 * i as f64, r)).collect();
        chart
            .draw_series(std::iter::once(PathElement::new(pts, grey.stroke_width(1))))
            .map_err(|e| plot_err(path, e))?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{ring:.0}"),
                (r - 0.03, -0.04),
                ("sans-serif", 12),
            )))
            .map_err(|e| plot_err(path, e))?;
        ring += 5.0;
    }
    for a in (0..=180).step_by(30) {
        let a = a as f64;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, 0.0), to_xy(a, 1.0)],
                grey.stroke_width(1),
            )))
            .map_err(|e| plot_err(path, e))?;
        let (x, y) = to_xy(a, 1.1);
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{a:.0}°"),
                (x - 0.04, y + 0.02),
                ("sans-serif", 13),
            )))
            .map_err(|e| plot_err(path, e))?;
    }
    for (i, c) in curves.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let pts: Vec<(f64, f64)> = c
            .angles_deg
            .iter()
            .zip(c.levels)
            // Levels below the innermost ring are left out, not drawn at the centre.
            .filter(|(a, l)| a.is_finite() && l.is_finite() && **l >= lo)
            .map(|(a, l)| to_xy(*a, ((l - lo) / span).min(1.0)))
            .collect();
        chart
            .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
            .map_err(|e| plot_err(path, e))?
            .label(c.name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        chart
            .draw_series(pts.iter().map(|p| Circle::new(*p, 3, colour.filled())))
            .map_err(|e| plot_err(path, e))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| plot_err(path, e))?;
    root.present().map_err(|e| plot_err(path, e))
}

/// One series of an [`xy_svg`] plot.
pub struct XySeries<'a> {
    /// Legend label.
    pub name: &'a str,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates (non-finite points are skipped).
    pub y: &'a [f64],
    /// Markers only (a reference's few stated values), else a line through markers.
    pub markers_only: bool,
}

/// A level against a distance or height: linear axes, or a logarithmic x axis (the lateral
/// decay) with ticks at 1, 2, 5 × 10^k.
pub fn xy_svg(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    log_x: bool,
    series: &[XySeries<'_>],
) -> Result<(), String> {
    let pts = |s: &XySeries<'_>| -> Vec<(f64, f64)> {
        s.x.iter()
            .zip(s.y)
            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!log_x || **x > 0.0))
            .map(|(x, y)| (*x, *y))
            .collect()
    };
    let all: Vec<(f64, f64)> = series.iter().flat_map(pts).collect();
    let fold = |f: fn(&(f64, f64)) -> f64| {
        all.iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    };
    let (x0, x1) = fold(|p| p.0);
    let (y0, y1) = fold(|p| p.1);
    let (y0, y1) = if y0.is_finite() {
        let lo = (y0 / 5.0).floor() * 5.0 - 5.0;
        (lo, with_legend_headroom(lo, y1, series.len(), 5.0))
    } else {
        (0.0, 100.0)
    };
    let (x0, x1) = if !x0.is_finite() {
        (0.0, 1.0)
    } else if log_x {
        (x0 / 1.3, x1 * 1.3)
    } else {
        let pad = 0.05 * (x1 - x0).max(1e-9);
        (x0 - pad, x1 + pad)
    };
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(path, e))?;
    let mut builder = ChartBuilder::on(&root);
    builder
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60);
    // the two axis kinds are different types: draw through one generic helper
    fn draw<'a, 'b: 'a, X>(
        path: &Path,
        mut chart: ChartContext<
            'a,
            SVGBackend<'b>,
            Cartesian2d<X, plotters::coord::types::RangedCoordf64>,
        >,
        x_label: &str,
        y_label: &str,
        series: &[XySeries<'_>],
        pts: &dyn Fn(&XySeries<'_>) -> Vec<(f64, f64)>,
    ) -> Result<(), String>
    where
        X: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
    {
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .map_err(|e| plot_err(path, e))?;
        for (i, s) in series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let p = pts(s);
            if s.markers_only {
                chart
                    .draw_series(p.iter().map(|q| Cross::new(*q, 6, colour.stroke_width(2))))
                    .map_err(|e| plot_err(path, e))?
                    .label(s.name)
                    .legend(move |(x, y)| Cross::new((x + 10, y), 6, colour.stroke_width(2)));
            } else {
                chart
                    .draw_series(LineSeries::new(p.clone(), colour.stroke_width(2)))
                    .map_err(|e| plot_err(path, e))?
                    .label(s.name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                chart
                    .draw_series(p.iter().map(|q| Circle::new(*q, 3, colour.filled())))
                    .map_err(|e| plot_err(path, e))?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| plot_err(path, e))
    }
    if log_x {
        let ticks: Vec<f64> = (-3..=4)
            .flat_map(|k| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(k)))
            .filter(|t| (x0..=x1).contains(t))
            .collect();
        let chart = builder
            .build_cartesian_2d((x0..x1).log_scale().with_key_points(ticks), y0..y1)
            .map_err(|e| plot_err(path, e))?;
        draw(path, chart, x_label, y_label, series, &pts)?;
    } else {
        let chart = builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| plot_err(path, e))?;
        draw(path, chart, x_label, y_label, series, &pts)?;
    }
    root.present().map_err(|e| plot_err(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn octave_ticks_are_apart_and_labelled_once() {
        let t = octave_ticks(100.0 / 1.2, 5000.0 * 1.2);
        assert_eq!(t, vec![125.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0]);
        let labels: Vec<String> = t.iter().map(|f| hz_label(*f)).collect();
        assert_eq!(labels, ["125", "250", "500", "1k", "2k", "4k"]);
        assert_eq!(hz_label(31.5), "31.5");
        assert_eq!(hz_label(2500.0), "2.5k");
        assert_eq!(hz_label(1250.0), "1.25k");
        assert_eq!(hz_label(3150.0), "3.15k");
        assert_eq!(hz_label(10000.0), "10k");
        // A range narrower than an octave still gets its two ends.
        assert_eq!(octave_ticks(300.0, 400.0), vec![300.0, 400.0]);
        // The extremes: 1 Hz … 20 kHz and beyond keep one tick an octave and short labels.
        let t = octave_ticks(0.9, 40000.0);
        let labels: Vec<String> = t.iter().map(|f| hz_label(*f)).collect();
        assert_eq!(
            labels,
            [
                "1", "2", "4", "8", "16", "31.5", "63", "125", "250", "500", "1k", "2k", "4k",
                "8k", "16k", "31.5k"
            ]
        );
        assert_eq!(hz_label(1.25), "1.25");
        assert_eq!(hz_label(0.315), "0.315");
        assert_eq!(hz_label(3.15), "3.15");
        assert_eq!(hz_label(12500.0), "12.5k");
        assert_eq!(hz_label(1258.925), "1.26k");
    }

    #[test]
    fn the_legend_gets_room_above_the_curves() {
        // 4 entries: 25 % of the axis above the highest level, rounded up to 5 dB
        let top = with_legend_headroom(95.0, 122.0, 4, 5.0);
        assert!(top >= 122.0 + 0.25 / 0.75 * 27.0, "{top}");
        assert_eq!(top % 5.0, 0.0);
        assert_eq!(top, 135.0);
        // one entry still clears the data
        assert!(with_legend_headroom(50.0, 120.0, 1, 5.0) > 120.0);
    }

    #[test]
    fn a_share_table_of_the_wrong_shape_is_an_error_not_a_panic() {
        let p = std::env::temp_dir().join(format!("railnoise-shares-{}.svg", std::process::id()));
        let labels: Vec<String> = ["100", "125", "160", "200"].map(String::from).to_vec();
        // [band][component] where [component][band] is expected
        let wrong = vec![vec![50.0, 40.0, 10.0]; 4];
        let e = shares_svg(&p, "t", &labels, &["rail", "wheel", "slab"], &wrong).unwrap_err();
        assert!(e.contains("expected 3 rows") && e.contains("of 4"), "{e}");
        let right = vec![vec![50.0; 4], vec![40.0; 4], vec![10.0; 4]];
        shares_svg(&p, "t", &labels, &["rail", "wheel", "slab"], &right).unwrap();
        std::fs::remove_file(&p).ok();
    }
}
