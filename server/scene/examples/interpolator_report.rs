//! Corpus figures for the interpolator coder (docs/interpolator-coding.md, "Corpus figures"):
//! every PositionInterpolator and OrientationInterpolator of `animated/` and `features/`
//! (files with syntax errors skipped), extracted and coded with the defaults of `wrlc encode`
//! (positions within 1e−4 of the scene diagonal, rotations within 1°, and again at 0.1°).
//! Prints the refusals, the key scales found (by `ScaleSource`, and the most common scales),
//! the key repairs, the largest errors, and the fallbacks to the decimal grid S = 10^D under
//! the default key rule and under the spec's strict rule (`last_digit_repair: false`).
//!
//! `cargo run --release -p wrl-scene --example interpolator_report`

use std::collections::BTreeMap;

use wrl_codec::interpolators::{
    encode_orientation_interpolator, encode_position_interpolator, KeyOptions, KeyReport,
    OrientationOptions, OrientationValues, PositionOptions, PositionValues, PrintedNumber,
    ScaleSource,
};
use wrl_scene::encode::{encode_tree, scene_diagonal, EncodeOptions, DEFAULT_TOLERANCE};
use wrl_scene::extract::{extract_interpolator, find_nodes, Found};
use wrl_scene::syntax_view::Value;
use wrl_scene::usage::Usage;

/// The most decimals of a printed number (exponents folded in: `2.5e-1` has 2).
fn decimals(text: &str) -> u32 {
    let t = text.trim().trim_start_matches(['+', '-']);
    let (mant, exp) = match t.find(['e', 'E']) {
        Some(i) => (&t[..i], t[i + 1..].parse::<i64>().unwrap_or(0)),
        None => (t, 0),
    };
    let frac = mant.find('.').map(|i| mant.len() - i - 1).unwrap_or(0) as i64;
    (frac - exp).max(0) as u32
}

fn max_decimals(keys: &[PrintedNumber<'_>]) -> u32 {
    keys.iter().map(|k| decimals(&k.text)).max().unwrap_or(0)
}

/// The scale is the printed decimal grid 10^D (the spec's "fall back to S = 10^d").
fn on_decimal_grid(r: &KeyReport, d: u32) -> bool {
    r.scale > 0 && grid(r.scale as i64, d)
}

/// S = 10^D for keys with decimals (integer keys on S = 1 are not a fallback).
fn grid(s: i64, d: u32) -> bool {
    d > 0 && s as f64 == 10f64.powi(d as i32)
}

/// Lines `(file, node, what)`, grouped by file and `what`: the count, the first node, `what`
/// and the first node's keys.
fn print_grouped(title: &str, items: &[(String, String, String, String)]) {
    let mut groups: Vec<(&str, &str, &str, &str, usize)> = Vec::new();
    for (file, node, what, keys) in items {
        match groups.iter_mut().find(|g| g.0 == file && g.2 == what) {
            Some(g) => g.4 += 1,
            None => groups.push((file, node, what, keys, 1)),
        }
    }
    println!("\n{title} ({} interpolators):", items.len());
    for (file, node, what, keys, n) in groups {
        println!("  {n:3} × {file} (e.g. {node}): {what}; keys {keys}");
    }
}

fn source_name(s: ScaleSource) -> &'static str {
    match s {
        ScaleSource::Raw => "Raw",
        ScaleSource::Exact => "Exact",
        ScaleSource::Strict => "Strict",
        ScaleSource::LastDigit => "LastDigit",
        ScaleSource::ExactF32 => "ExactF32",
        ScaleSource::DecimalGrid => "DecimalGrid",
        ScaleSource::Quantized => "Quantized",
    }
}

/// The key texts of any interpolator (for the keys-only count over all six types).
fn key_texts(found: &Found<'_>) -> Option<Vec<(String, f64)>> {
    let text = match found.node.field("key")?.value()? {
        Value::NumArray(t) => t.text().to_vec(),
        Value::Sf(n) | Value::Mf(n) => n.text().to_vec(),
        _ => return None,
    };
    wrl_syntax::numbers::words(&text)
        .map(|(_, w)| {
            Some((
                String::from_utf8_lossy(w).into_owned(),
                wrl_syntax::numbers::parse_float(w)?,
            ))
        })
        .collect()
}

fn short_keys(keys: &[PrintedNumber<'_>], n: usize) -> String {
    let mut s: Vec<String> = keys.iter().take(n).map(|k| k.text.to_string()).collect();
    if keys.len() > n {
        s.push(format!("… ({} keys)", keys.len()));
    }
    s.join(" ")
}

#[derive(Default)]
struct KeyStats {
    multi: usize,
    by_source: BTreeMap<&'static str, usize>,
    grid: usize,
    grid_by_source: BTreeMap<&'static str, usize>,
}

impl KeyStats {
    fn add(&mut self, r: &KeyReport, k: usize, d: u32) {
        if k < 3 {
            return;
        }
        self.multi += 1;
        *self.by_source.entry(source_name(r.source)).or_default() += 1;
        if on_decimal_grid(r, d) {
            self.grid += 1;
            *self
                .grid_by_source
                .entry(source_name(r.source))
                .or_default() += 1;
        }
    }
}

struct Case {
    file: String,
    node: String,
    d: u32,
    default: (i32, ScaleSource),
    strict: (i32, ScaleSource),
    keys: String,
}

fn main() {
    let Some(dir) = wrl_corpus::corpus_dir() else {
        eprintln!("no corpus at ../shared/corpus");
        std::process::exit(1);
    };
    let strict_keys = KeyOptions {
        last_digit_repair: false,
        ..Default::default()
    };
    let (mut files, mut skipped) = (0usize, Vec::new());
    let mut found_count: BTreeMap<&'static str, usize> = BTreeMap::new();
    let mut extraction_refusals: BTreeMap<String, usize> = BTreeMap::new();
    // tolerance → reason → count
    let mut codec_refusals: BTreeMap<&'static str, BTreeMap<String, usize>> = BTreeMap::new();
    let mut coded: BTreeMap<(&'static str, &'static str), usize> = BTreeMap::new();
    let mut by_source: BTreeMap<&'static str, usize> = BTreeMap::new();
    let mut raw_by_keys: BTreeMap<&'static str, usize> = BTreeMap::new();
    let mut scales: BTreeMap<i32, usize> = BTreeMap::new();
    let (mut repaired_keys, mut repaired_nodes) = (0usize, 0usize);
    let mut largest_repair = (0.0f64, String::new());
    let mut largest_quantized = (0.0f64, String::new());
    let mut pos_err = (0.0f64, String::new());
    // tolerance → (at keys, between keys, where)
    let mut rot_err: BTreeMap<&'static str, (f64, f64, String)> = BTreeMap::new();
    let (mut default_stats, mut strict_stats) = (KeyStats::default(), KeyStats::default());
    let mut census: Vec<CensusRow> = Vec::new();
    let mut cases: Vec<Case> = Vec::new();
    let mut not_smaller = 0usize;

    for (name, path) in wrl_corpus::scene_paths(&dir) {
        if !(name.starts_with("animated/") || name.starts_with("features/")) {
            continue;
        }
        let Ok(bytes) = wrl_corpus::read_maybe_gzip(&path) else {
            skipped.push(format!("{name} (unreadable)"));
            continue;
        };
        files += 1;
        let tree = wrl_syntax::parse(bytes);
        if wrl_scene::check(&tree).iter().any(|d| d.code == "syntax") {
            key_census(&tree, &name, true, strict_keys, &mut census);
            skipped.push(name);
            continue;
        }
        let usage = Usage::of_tree(&tree);
        let diagonal = scene_diagonal(&tree);
        let pos_values = if diagonal > 0.0 {
            PositionValues::Tolerance(DEFAULT_TOLERANCE * diagonal)
        } else {
            PositionValues::Bits(12)
        };

        key_census(&tree, &name, false, strict_keys, &mut census);

        for (ty, per) in [
            ("PositionInterpolator", 3usize),
            ("OrientationInterpolator", 4usize),
        ] {
            for found in find_nodes(&tree, ty) {
                *found_count.entry(ty).or_default() += 1;
                let def = found
                    .node
                    .def_name()
                    .map(|t| t.text_lossy().into_owned())
                    .unwrap_or_else(|| "-".into());
                let place = format!("{name} {ty} {def}");
                let arrays = match extract_interpolator(&found, &usage, per) {
                    Ok(a) => a,
                    Err(r) => {
                        *extraction_refusals.entry(r.to_string()).or_default() += 1;
                        continue;
                    }
                };
                let keys: Vec<PrintedNumber<'_>> = arrays
                    .keys
                    .iter()
                    .map(|k| PrintedNumber::new(k.text.as_str(), k.value))
                    .collect();
                let d = max_decimals(&keys);
                // The key coding does not depend on the values: take it from the first success.
                let mut key_report: Option<KeyReport> = None;
                let strict_report: Option<KeyReport>;
                if per == 3 {
                    let values: Vec<[f64; 3]> = arrays
                        .values
                        .chunks_exact(3)
                        .map(|c| [c[0], c[1], c[2]])
                        .collect();
                    let opts = PositionOptions {
                        keys: KeyOptions::default(),
                        values: pos_values,
                    };
                    match encode_position_interpolator(&keys, &values, &opts) {
                        Ok(enc) => {
                            *coded.entry((ty, "default")).or_default() += 1;
                            let rel = if diagonal > 0.0 {
                                enc.report.max_error / diagonal
                            } else {
                                enc.report.max_error
                            };
                            if rel > pos_err.0 {
                                pos_err = (rel, place.clone());
                            }
                            key_report = Some(enc.report.keys);
                        }
                        Err(e) => {
                            *codec_refusals
                                .entry("positions")
                                .or_default()
                                .entry(e.to_string())
                                .or_default() += 1
                        }
                    }
                    let opts = PositionOptions {
                        keys: strict_keys,
                        values: PositionValues::Raw,
                    };
                    strict_report = encode_position_interpolator(&keys, &values, &opts)
                        .ok()
                        .map(|e| e.report.keys);
                } else {
                    let values: Vec<[f64; 4]> = arrays
                        .values
                        .chunks_exact(4)
                        .map(|c| [c[0], c[1], c[2], c[3]])
                        .collect();
                    for (label, degrees) in [("1°", 1.0), ("0.1°", 0.1)] {
                        let opts = OrientationOptions {
                            keys: KeyOptions::default(),
                            values: OrientationValues::Tolerance { degrees },
                        };
                        match encode_orientation_interpolator(&keys, &values, &opts) {
                            Ok(enc) => {
                                *coded.entry((ty, label)).or_default() += 1;
                                let v = &enc.report.values;
                                let e = rot_err.entry(label).or_insert((0.0, 0.0, String::new()));
                                e.0 = e.0.max(v.max_key_error_deg);
                                if v.max_interpolated_error_deg > e.1 {
                                    e.1 = v.max_interpolated_error_deg;
                                    e.2 = place.clone();
                                }
                                key_report.get_or_insert(enc.report.keys);
                            }
                            Err(e) => {
                                *codec_refusals
                                    .entry(label)
                                    .or_default()
                                    .entry(e.to_string())
                                    .or_default() += 1
                            }
                        }
                    }
                    let opts = OrientationOptions {
                        keys: strict_keys,
                        values: OrientationValues::Raw,
                    };
                    strict_report = encode_orientation_interpolator(&keys, &values, &opts)
                        .ok()
                        .map(|e| e.report.keys);
                }
                let Some(r) = key_report else { continue };
                let source = source_name(r.source);
                *by_source.entry(source).or_default() += 1;
                if r.source == ScaleSource::Raw {
                    *raw_by_keys
                        .entry(if keys.len() < 3 {
                            "1 or 2 keys"
                        } else {
                            "3 or more keys"
                        })
                        .or_default() += 1;
                }
                if r.scale > 0 {
                    *scales.entry(r.scale).or_default() += 1;
                }
                match r.source {
                    ScaleSource::Strict | ScaleSource::LastDigit => {
                        repaired_keys += r.repaired.len();
                        repaired_nodes += usize::from(!r.repaired.is_empty());
                        if r.max_error > largest_repair.0 {
                            let k = r.repaired.iter().max_by(|a, b| {
                                (a.printed - a.decoded as f64)
                                    .abs()
                                    .total_cmp(&(b.printed - b.decoded as f64).abs())
                            });
                            let what = k
                                .map(|k| {
                                    format!(
                                        "key {} printed {} → {} (S = {})",
                                        k.index, keys[k.index].text, k.decoded, r.scale
                                    )
                                })
                                .unwrap_or_default();
                            largest_repair = (r.max_error, format!("{place}: {what}"));
                        }
                    }
                    ScaleSource::Quantized if r.max_error > largest_quantized.0 => {
                        largest_quantized = (r.max_error, format!("{place} (S = {})", r.scale));
                    }
                    _ => {}
                }
                default_stats.add(&r, keys.len(), d);
                if let Some(s) = &strict_report {
                    strict_stats.add(s, keys.len(), d);
                    if keys.len() >= 3 && on_decimal_grid(&r, d) != on_decimal_grid(s, d) {
                        cases.push(Case {
                            file: name.clone(),
                            node: format!("{ty} {def}"),
                            d,
                            default: (r.scale, r.source),
                            strict: (s.scale, s.source),
                            keys: short_keys(&keys, 12),
                        });
                    }
                }
            }
        }

        // What `wrlc encode` adds: a node whose coded text would not be shorter stays as it is.
        let enc = encode_tree(
            &tree,
            &EncodeOptions {
                meshes: false,
                ..EncodeOptions::default()
            },
        );
        not_smaller += enc
            .nodes
            .iter()
            .filter(|n| {
                n.result
                    .as_ref()
                    .err()
                    .is_some_and(|e| matches!(e, wrl_scene::encode::Refusal::NotSmaller { .. }))
            })
            .count();
    }

    println!("# Interpolator corpus report (animated/ and features/)\n");
    println!(
        "files read: {files}; skipped for syntax errors: {}",
        skipped.len()
    );
    for s in &skipped {
        println!("  skipped {s}");
    }
    let total: usize = found_count.values().sum();
    println!("\ninterpolators found: {total} ({})", fmt_map(&found_count));
    let n_extract: usize = extraction_refusals.values().sum();
    println!("refused at extraction: {n_extract}");
    for (reason, n) in &extraction_refusals {
        println!("  {n:4}  {reason}");
    }
    for label in ["positions", "1°", "0.1°"] {
        let m = codec_refusals.get(label).cloned().unwrap_or_default();
        println!(
            "refused by the codec ({label}): {}",
            m.values().sum::<usize>()
        );
        for (reason, n) in &m {
            println!("  {n:4}  {reason}");
        }
    }
    println!(
        "coded: {} PositionInterpolator; OrientationInterpolator {} at 1°, {} at 0.1°",
        coded
            .get(&("PositionInterpolator", "default"))
            .unwrap_or(&0),
        coded.get(&("OrientationInterpolator", "1°")).unwrap_or(&0),
        coded
            .get(&("OrientationInterpolator", "0.1°"))
            .unwrap_or(&0)
    );
    println!("(`wrlc encode` also leaves {not_smaller} coded interpolators as they are because their coded text would not be shorter)");

    println!("\n## Key scales (default key options)\n");
    let coded_total: usize = by_source.values().sum();
    println!(
        "coded interpolators by ScaleSource ({coded_total}): {}",
        fmt_map(&by_source)
    );
    println!("  of them Raw: {}", fmt_map(&raw_by_keys));
    let mut hist: Vec<(i32, usize)> = scales.into_iter().collect();
    hist.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    println!(
        "distinct scales: {}; the 15 most common (scale: count):",
        hist.len()
    );
    println!(
        "  {}",
        hist.iter()
            .take(15)
            .map(|(s, n)| format!("{s}: {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("repaired keys: {repaired_keys} in {repaired_nodes} interpolators");
    println!(
        "largest key repair: {:.3e} — {}",
        largest_repair.0, largest_repair.1
    );
    if largest_quantized.0 > 0.0 {
        println!(
            "largest quantized-key error: {:.3e} — {}",
            largest_quantized.0, largest_quantized.1
        );
    }

    println!("\n## Largest errors\n");
    println!(
        "positions (tolerance 1e-4 × diagonal): {:.3e} of the diagonal — {}",
        pos_err.0, pos_err.1
    );
    for label in ["1°", "0.1°"] {
        if let Some((k, b, at)) = rot_err.get(label) {
            println!("rotations at {label}: {k:.6}° at keys, {b:.6}° between keys (largest between keys: {at})");
        }
    }

    println!("\n## Decimal-grid fallbacks (S = 10^D), interpolators with 3 or more keys\n");
    println!(
        "Position/Orientation: {} multi-key; S = 10^D: {} with the strict rule ({}), {} with the default rule ({})",
        default_stats.multi,
        strict_stats.grid,
        fmt_map(&strict_stats.grid_by_source),
        default_stats.grid,
        fmt_map(&default_stats.grid_by_source)
    );
    println!(
        "  strict rule by ScaleSource: {}",
        fmt_map(&strict_stats.by_source)
    );
    println!(
        "  default rule by ScaleSource: {}",
        fmt_map(&default_stats.by_source)
    );
    print_census(&census);
    let items: Vec<_> = cases
        .iter()
        .map(|c| {
            let what = format!(
                "D = {}, strict S = {} {}, default S = {} {}",
                c.d,
                c.strict.0,
                source_name(c.strict.1),
                c.default.0,
                source_name(c.default.1)
            );
            (c.file.clone(), c.node.clone(), what, c.keys.clone())
        })
        .collect();
    print_grouped(
        "on S = 10^D under one of this coder's strict and default rules but not the other",
        &items,
    );
}

/// One interpolator's keys under four rules (for the comparison with the spec's 172/117).
struct CensusRow {
    file: String,
    node: String,
    plain_pos_ori: bool,
    syntax_errors: bool,
    k: usize,
    d: u32,
    /// The spec's rule as written (first S, ε = ½·10^−d), and with ε = 10^−d.
    spec_half: Option<i64>,
    spec_unit: Option<i64>,
    /// This coder with `last_digit_repair: false`, and with the defaults.
    ours_strict: (i32, ScaleSource),
    ours_default: (i32, ScaleSource),
    keys: String,
}

/// Every interpolator of the six VRML97 types, keys only.
fn key_census(
    tree: &wrl_syntax::Tree,
    name: &str,
    syntax_errors: bool,
    strict: KeyOptions,
    out: &mut Vec<CensusRow>,
) {
    for ty in [
        "PositionInterpolator",
        "OrientationInterpolator",
        "ScalarInterpolator",
        "ColorInterpolator",
        "CoordinateInterpolator",
        "NormalInterpolator",
    ] {
        for found in find_nodes(tree, ty) {
            let Some(texts) = key_texts(&found) else {
                continue;
            };
            if texts.is_empty() {
                continue;
            }
            let keys: Vec<PrintedNumber<'_>> = texts
                .iter()
                .map(|(t, v)| PrintedNumber::new(t.as_str(), *v))
                .collect();
            let zeros = vec![[0.0; 3]; keys.len()];
            let ours = |opts: KeyOptions| {
                let o = PositionOptions {
                    keys: opts,
                    values: PositionValues::Raw,
                };
                encode_position_interpolator(&keys, &zeros, &o)
                    .map(|e| (e.report.keys.scale, e.report.keys.source))
                    .unwrap_or((0, ScaleSource::Raw))
            };
            let def = found
                .node
                .def_name()
                .map(|t| t.text_lossy().into_owned())
                .unwrap_or_else(|| "-".into());
            out.push(CensusRow {
                file: name.to_string(),
                node: format!("{ty} {def}"),
                plain_pos_ori: matches!(ty, "PositionInterpolator" | "OrientationInterpolator"),
                syntax_errors,
                k: keys.len(),
                d: max_decimals(&keys),
                spec_half: spec_scale(&keys, false),
                spec_unit: spec_scale(&keys, true),
                ours_strict: ours(strict),
                ours_default: ours(KeyOptions::default()),
                keys: short_keys(&keys, 10),
            });
        }
    }
}

/// A plain decimal `[-]digits[.digits]` as (mantissa, decimals); `None` with an exponent.
fn plain_decimal(text: &str) -> Option<(i128, u32)> {
    let t = text.trim();
    let (neg, t) = match t.strip_prefix('-') {
        Some(r) => (true, r),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    let (int, frac) = t.split_once('.').unwrap_or((t, ""));
    if int.is_empty() && frac.is_empty()
        || !int.bytes().chain(frac.bytes()).all(|b| b.is_ascii_digit())
    {
        return None;
    }
    let m: i128 = format!("{int}{frac}").parse().ok()?;
    Some((if neg { -m } else { m }, frac.len() as u32))
}

/// The spec's §7.1 search as written: the first S ≤ min(10^d, 100000) within ε of every key
/// (ε = ½·10^−d, or 10^−d with `unit`) keeping the order of the keys, else 10^d for d ≤ 9.
/// Exact integer arithmetic (the spec's float margin only admits the exact boundary). `None`:
/// K < 2, exponent notation or d > 9 (the spec's lossy fallback).
fn spec_scale(keys: &[PrintedNumber<'_>], unit: bool) -> Option<i64> {
    if keys.len() < 2 {
        return None;
    }
    let decs: Vec<(i128, u32)> = keys
        .iter()
        .map(|k| plain_decimal(&k.text))
        .collect::<Option<_>>()?;
    let d = decs.iter().map(|x| x.1).max()?;
    if d > 9 {
        return None;
    }
    let pow = 10i128.pow(d);
    let a: Vec<i128> = decs.iter().map(|&(m, dd)| m * 10i128.pow(d - dd)).collect();
    let rha = |n: i128| {
        if n >= 0 {
            (2 * n + pow) / (2 * pow)
        } else {
            -((-2 * n + pow) / (2 * pow))
        }
    };
    'scale: for s in 1..=pow.min(100_000) {
        let mut prev = 0i128;
        for j in 0..a.len() {
            let n = a[j] * s;
            let i = rha(n);
            let e = (n - i * pow).abs();
            if (unit && e > s) || (!unit && 2 * e > s) {
                continue 'scale;
            }
            if j > 0 && i.cmp(&prev) != a[j].cmp(&a[j - 1]) {
                continue 'scale;
            }
            prev = i;
        }
        return Some(s as i64);
    }
    Some(pow as i64)
}

fn print_census(rows: &[CensusRow]) {
    println!("\nThe spec's rule (first S; exact arithmetic) against this coder, S = 10^D counts:");
    println!("  selection                                     multi-key  spec ½·10^-D  spec 10^-D  ours strict  ours default");
    let selections: [(&str, usize, bool, bool); 6] = [
        ("Position/Orientation, K ≥ 3", 3, true, false),
        ("Position/Orientation, K ≥ 2", 2, true, false),
        ("all six types, K ≥ 3", 3, false, false),
        ("all six types, K ≥ 2", 2, false, false),
        (
            "all six types, K ≥ 3, with syntax-error files",
            3,
            false,
            true,
        ),
        (
            "all six types, K ≥ 2, with syntax-error files",
            2,
            false,
            true,
        ),
    ];
    for (label, min_k, pos_ori, with_errors) in selections {
        let sel: Vec<&CensusRow> = rows
            .iter()
            .filter(|r| {
                r.k >= min_k && (!pos_ori || r.plain_pos_ori) && (with_errors || !r.syntax_errors)
            })
            .collect();
        let count = |f: &dyn Fn(&CensusRow) -> bool| sel.iter().filter(|r| f(r)).count();
        println!(
            "  {label:<45} {:>9}  {:>12}  {:>10}  {:>11}  {:>12}",
            sel.len(),
            count(&|r| r.spec_half.is_some_and(|s| grid(s, r.d))),
            count(&|r| r.spec_unit.is_some_and(|s| grid(s, r.d))),
            count(&|r| r.ours_strict.0 > 0 && grid(r.ours_strict.0 as i64, r.d)),
            count(&|r| r.ours_default.0 > 0 && grid(r.ours_default.0 as i64, r.d)),
        );
    }
    let pos_ori: Vec<&CensusRow> = rows
        .iter()
        .filter(|r| r.k >= 3 && r.plain_pos_ori && !r.syntax_errors)
        .collect();
    let spec = |s: Option<i64>| s.map(|s| s.to_string()).unwrap_or_else(|| "none".into());
    let items: Vec<_> = pos_ori
        .iter()
        .filter(|r| r.spec_half != Some(r.ours_strict.0 as i64))
        .map(|r| {
            let what = format!(
                "D = {}, spec ½ S = {}, ours strict S = {} {}, default S = {} {}",
                r.d,
                spec(r.spec_half),
                r.ours_strict.0,
                source_name(r.ours_strict.1),
                r.ours_default.0,
                source_name(r.ours_default.1)
            );
            (r.file.clone(), r.node.clone(), what, r.keys.clone())
        })
        .collect();
    print_grouped("Position/Orientation, K ≥ 3: the spec's ½-unit rule and this coder's strict mode pick different S", &items);
    let items: Vec<_> = pos_ori
        .iter()
        .filter(|r| {
            r.spec_unit.is_some_and(|s| grid(s, r.d))
                != (r.ours_default.0 > 0 && grid(r.ours_default.0 as i64, r.d))
        })
        .map(|r| {
            let what = format!(
                "D = {}, spec 10^-D S = {}, ours default S = {} {}",
                r.d,
                spec(r.spec_unit),
                r.ours_default.0,
                source_name(r.ours_default.1)
            );
            (r.file.clone(), r.node.clone(), what, r.keys.clone())
        })
        .collect();
    print_grouped("Position/Orientation, K ≥ 3: on S = 10^D under one of the spec's 10^-D rule and this coder's default but not the other", &items);
}

fn fmt_map<K: std::fmt::Display>(m: &BTreeMap<K, usize>) -> String {
    m.iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}
