//! Sweeps: the file is data with clear errors; points depend only on the
//! sweep and their number; shards partition a sweep into whole groups;
//! a run gives the same rows on any number of threads, after an
//! interruption and resume, and split into shards and merged; and what the
//! rows say is physics: the independent Lagrangian model agrees everywhere,
//! the model without wheel dynamics always underestimates the impulse, and
//! an engine point is the scene `caster run` runs.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use caster_registry::{RapierMultibody, RestCache, Scene, run_scene};
use caster_sweep::{
    Column, JOURNAL_FILE, RunOptions, Shard, Status, SweepPlan, merge_outputs, run_sweep,
    write_outputs,
};

/// The Lagrangian model's KKT impulse shares no formula with Eq. 62 and
/// agrees with it to rounding: a few hundred flops and one 15×15 solve.
const LAGRANGIAN_AGREEMENT_REL: f64 = 1e-10;

/// Relative errors at two speeds of one configuration are the same ratio of
/// two impulses each linear in the speed: equal up to a few roundings.
const SPEED_INDEPENDENCE_ABS: f64 = 1e-12;
/// The worst incomplete-model error must differ between head-on and 30°
/// incidence by more than this (the effective mass depends on the normal;
/// in this grid they are 32.4 % and 26.3 %, so 0.1 % cannot be rounding).
const INCIDENCE_DEPENDENCE_ABS: f64 = 1e-3;

fn plan(text: &str) -> SweepPlan {
    SweepPlan::from_toml_str(text, "test.toml", "test").unwrap()
}

fn err(text: &str) -> String {
    SweepPlan::from_toml_str(text, "bad.toml", "bad")
        .unwrap_err()
        .to_string()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caster-sweep-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const HEAD: &str = "description = \"t\"\ncompare = \"analytic\"\n";

/// 4 × 3 steering configurations × 2 incidences × 2 speeds = 48 points in
/// groups of 4.
const GRID: &str = "description = \"t\"\ncompare = \"analytic\"\n[sample]\nkind = \"grid\"\n[axes]\nphi1_deg = { from = 0, to = 270, steps = 4 }\nphi2_deg = { values = [0, 45, 90] }\nincidence_deg = { values = [0, 30] }\nspeed_m_per_s = { values = [0.5, 1.0] }\n";

const RANDOM: &str = "description = \"t\"\ncompare = \"analytic\"\n[sample]\nkind = \"random\"\ncount = 2000\nseed = 7\n[axes]\nphi1_deg = { from = -180, to = 180 }\nphi2_deg = { from = -180, to = 180 }\nphi3_deg = { from = -180, to = 180 }\ndirection_deg = { from = -180, to = 180 }\nincidence_deg = { from = -70, to = 70 }\nrestitution = { from = 0, to = 1 }\n";

/// 2 steering configurations × 2 incidences, in Rapier (groups of 2).
const ENGINE: &str = "description = \"t\"\ncompare = \"engine\"\n[sample]\nkind = \"grid\"\n[axes]\nphi1_deg = { values = [0, 90] }\nincidence_deg = { values = [0, 30] }\n[wall]\nrestitution_mode = \"harness\"\n[engine]\ndt_s = 0.00025\nstabilization_iterations = 16\nwheel_friction = 1000.0\n";

#[test]
fn bad_sweep_files_name_file_line_and_key() {
    let e = err(&format!(
        "{HEAD}[sample]\nkind = \"grid\"\n[axes]\nphi1_deg = {{ from = 0, to = 90 }}\n"
    ));
    assert!(
        e.starts_with("bad.toml:6:1:") && e.contains("axes.phi1_deg") && e.contains("steps"),
        "{e}"
    );
    let e = err(&format!(
        "{HEAD}[sample]\nkind = \"random\"\ncount = 5\nseed = 1\n[axes]\nphi1_deg = {{ from = 0, to = 90, steps = 3 }}\n"
    ));
    assert!(e.starts_with("bad.toml:8:1:") && e.contains("grids"), "{e}");
    let e = err(&format!(
        "{HEAD}[sample]\nkind = \"grid\"\n[axes]\ndt_s = {{ values = [0.001] }}\n"
    ));
    assert!(
        e.contains("axes.dt_s") && e.contains("compare = \"engine\""),
        "{e}"
    );
    let e = err(&format!(
        "{HEAD}[sample]\nkind = \"grid\"\n[axes]\nincidence_deg = {{ values = [0, 85] }}\n"
    ));
    assert!(
        e.starts_with("bad.toml:6:1:") && e.contains("85") && e.contains("(-80, 80)"),
        "{e}"
    );
    let e = err(&format!(
        "{HEAD}[sample]\nkind = \"grid\"\n[axes]\nphi4_deg = 0\n"
    ));
    assert!(
        e.starts_with("bad.toml:6:") && e.contains("phi4_deg"),
        "{e}"
    );
    let e = err(&format!(
        "{HEAD}[sample]\nkind = \"random\"\ncount = 0\nseed = 1\n"
    ));
    assert!(e.contains("sample.count"), "{e}");
    let e = err("description = \"t\"\ncompare = \"engine\"\n[sample]\nkind = \"grid\"\n");
    assert!(e.contains("wall.restitution_mode"), "{e}");
    let e = err(&format!(
        "{HEAD}[sample]\nkind = \"grid\"\n[axes]\nspeed_m_per_s = {{ values = [] }}\n"
    ));
    assert!(e.contains("empty"), "{e}");
    let e = err(&format!("{HEAD}[sample]\nkind = \"sobol\"\n"));
    assert!(e.starts_with("bad.toml:4:") && e.contains("sobol"), "{e}");
    let e = err(
        "description = \"t\"\ncompare = \"engine\"\n[sample]\nkind = \"grid\"\n[wall]\nrestitution_mode = \"harness\"\n[axes]\nstabilization_iterations = { values = [2.5] }\n",
    );
    assert!(e.contains("whole numbers"), "{e}");
}

#[test]
fn grid_points_are_every_combination_last_axis_fastest() {
    let p = plan(GRID);
    assert_eq!(p.total, 48);
    assert_eq!(
        p.group_size(),
        4,
        "incidence × speed: the axes that do not change settling"
    );
    let first = p.point(0);
    assert_eq!(
        (first.phi_deg, first.incidence_deg, first.speed_m_per_s),
        ([0.0; 3], 0.0, 0.5)
    );
    assert_eq!(p.point(1).speed_m_per_s, 1.0);
    assert_eq!(p.point(2).incidence_deg, 30.0);
    assert_eq!(p.point(4).phi_deg, [0.0, 45.0, 0.0]);
    assert_eq!(p.point(47).phi_deg, [270.0, 90.0, 0.0]);
    let mut seen: Vec<[u64; 4]> = (0..p.total)
        .map(|i| {
            let q = p.point(i);
            [q.phi_deg[0], q.phi_deg[1], q.incidence_deg, q.speed_m_per_s].map(f64::to_bits)
        })
        .collect();
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(seen.len(), 48, "no combination twice");
}

#[test]
fn random_points_depend_on_seed_and_number_only_and_stay_in_range() {
    let p = plan(RANDOM);
    let again = plan(RANDOM);
    for i in [0, 1, 999, 1999] {
        assert_eq!(p.point(i), again.point(i));
    }
    let other = plan(&RANDOM.replace("seed = 7", "seed = 8"));
    assert_ne!(p.point(3).phi_deg, other.point(3).phi_deg);
    for i in 0..p.total {
        let q = p.point(i);
        assert!(q.phi_deg.iter().all(|a| (-180.0..180.0).contains(a)));
        assert!((-70.0..70.0).contains(&q.incidence_deg));
        assert!((0.0..1.0).contains(&q.restitution));
    }
    // the whole-number axis takes both ends
    let ints = plan(
        "description = \"t\"\ncompare = \"engine\"\n[sample]\nkind = \"random\"\ncount = 200\nseed = 3\n[wall]\nrestitution_mode = \"harness\"\n[axes]\nstabilization_iterations = { from = 1, to = 3 }\n",
    );
    let mut got: Vec<usize> = (0..200)
        .map(|i| ints.point(i).stabilization_iterations)
        .collect();
    got.sort_unstable();
    got.dedup();
    assert_eq!(got, vec![1, 2, 3]);
}

#[test]
fn shards_partition_a_sweep_into_whole_groups() {
    for text in [GRID, RANDOM] {
        let p = plan(text);
        for n in 1..=5 {
            let mut all: Vec<u64> = Vec::new();
            for k in 1..=n {
                let shard = Shard {
                    number: k,
                    count: n,
                };
                let points: Vec<u64> = p.shard_points(shard).collect();
                assert_eq!(points.len() as u64, p.shard_size(shard));
                assert!(points.iter().all(|&i| p.in_shard(shard, i)));
                // a group is never split between shards
                for &i in &points {
                    let g = i / p.group_size();
                    assert!(
                        (g * p.group_size()..(g + 1) * p.group_size())
                            .all(|j| j >= p.total || p.in_shard(shard, j))
                    );
                }
                all.extend(points);
            }
            all.sort_unstable();
            assert_eq!(all, (0..p.total).collect::<Vec<_>>(), "{n} shards");
        }
    }
    assert_eq!(
        "2/8".parse::<Shard>().unwrap(),
        Shard {
            number: 2,
            count: 8
        }
    );
    for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
        let e = bad.parse::<Shard>().unwrap_err();
        assert!(e.is_input() && e.to_string().contains("K/N"), "{bad}");
    }
}

fn run(plan: &SweepPlan, dir: &Path, shard: Shard, threads: usize) -> Vec<caster_sweep::Row> {
    let cancel = AtomicBool::new(false);
    let outcome = run_sweep(
        plan,
        &RunOptions {
            shard,
            threads,
            out_dir: dir,
            fresh: true,
            cancel: &cancel,
        },
        &mut |_, _, _| {},
    )
    .unwrap();
    assert!(outcome.complete);
    outcome.rows
}

#[test]
fn analytic_rows_are_physics_the_lagrangian_agrees_and_the_incomplete_model_falls_short() {
    let p = plan(RANDOM);
    let rows = run(&p, &tmp("physics"), Shard::WHOLE, 2);
    assert_eq!(rows.len(), 2000);
    for r in &rows {
        assert_eq!(r.status, Status::Ok, "{}", r.note);
        let lag = r.get(Column::LagrangianRel).unwrap();
        assert!(
            lag.abs() < LAGRANGIAN_AGREEMENT_REL,
            "point {}: {lag}",
            r.point
        );
        // leaving out the wheels' inertia leaves out positive-definite
        // terms: the effective mass, and so the impulse, can only drop
        let inc = r.get(Column::IncompleteRel).unwrap();
        assert!(inc < 0.0, "point {}: {inc}", r.point);
        // e = 0 plastic ... e = 1 elastic: the exact energy loss ½(1−e²)m v_n²
        assert!(r.get(Column::ExactEnergy).unwrap() >= 0.0);
    }
}

#[test]
fn the_same_rows_on_any_thread_count_after_a_resume_and_from_merged_shards() {
    let p = plan(GRID);
    let whole_dir = tmp("whole");
    let one = run(&p, &whole_dir, Shard::WHOLE, 1);
    let two = run(&p, &tmp("two"), Shard::WHOLE, 2);
    assert_eq!(one, two);
    write_outputs(&whole_dir, &p, Shard::WHOLE, &one).unwrap();

    // Interrupt after the first row (as Ctrl-C does: workers take no new
    // point) — engine points, slow enough to be caught mid-sweep — cut the
    // journal's last line short (as kill -9 can), then resume.
    // Twenty-four points: the workers outrun the collector's callback by a
    // few points under load (six points once all finished before the
    // cancel was seen, with the other tests of this file on both cores).
    let slow = plan(&ENGINE.replace(
        "values = [0, 90]",
        "values = [0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300, 330]",
    ));
    let slow_whole = run(&slow, &tmp("slow-whole"), Shard::WHOLE, 2);
    let dir = tmp("resume");
    let cancel = AtomicBool::new(false);
    let first = run_sweep(
        &slow,
        &RunOptions {
            shard: Shard::WHOLE,
            threads: 2,
            out_dir: &dir,
            fresh: true,
            cancel: &cancel,
        },
        &mut |done, _, _| {
            if done >= 1 {
                cancel.store(true, Ordering::Relaxed);
            }
        },
    )
    .unwrap();
    assert!(
        !first.complete && !first.rows.is_empty() && first.rows.len() < 24,
        "{}",
        first.rows.len()
    );
    let journal = dir.join(JOURNAL_FILE);
    let text = std::fs::read_to_string(&journal).unwrap();
    std::fs::write(&journal, &text[..text.len() - 7]).unwrap();
    cancel.store(false, Ordering::Relaxed);
    let second = run_sweep(
        &slow,
        &RunOptions {
            shard: Shard::WHOLE,
            threads: 2,
            out_dir: &dir,
            fresh: false,
            cancel: &cancel,
        },
        &mut |_, _, _| {},
    )
    .unwrap();
    assert!(second.complete);
    assert_eq!(
        second.resumed as usize,
        first.rows.len() - 1,
        "the cut line is evaluated again"
    );
    assert_eq!(second.rows, slow_whole);

    // A journal of another sweep is refused, not mixed in.
    let other = plan(&ENGINE.replace("values = [0, 90]", "values = [0, 45]"));
    let e = run_sweep(
        &other,
        &RunOptions {
            shard: Shard::WHOLE,
            threads: 1,
            out_dir: &dir,
            fresh: false,
            cancel: &cancel,
        },
        &mut |_, _, _| {},
    )
    .unwrap_err();
    assert!(
        e.is_input(),
        "a journal of another sweep is the user's input"
    );
    let e = e.to_string();
    assert!(e.contains("another sweep") && e.contains("--fresh"), "{e}");

    // Three shards, merged in any order: the same files, byte for byte.
    let shard_dirs: Vec<PathBuf> = (1..=3).map(|k| tmp(&format!("shard{k}"))).collect();
    for (k, d) in (1..=3).zip(&shard_dirs) {
        let shard = Shard {
            number: k,
            count: 3,
        };
        let rows = run(&p, d, shard, 2);
        write_outputs(d, &p, shard, &rows).unwrap();
    }
    let merged = tmp("merged");
    let order = [
        shard_dirs[2].clone(),
        shard_dirs[0].clone(),
        shard_dirs[1].clone(),
    ];
    let (_, rows, files) = merge_outputs(&merged, &order).unwrap();
    assert_eq!(rows, one);
    assert!(files.len() >= 4);
    for f in &files {
        let name = f.strip_prefix(&merged).unwrap();
        let a = std::fs::read(whole_dir.join(name)).unwrap();
        let b = std::fs::read(f).unwrap();
        assert!(
            a == b,
            "{} differs between one run and merged shards",
            name.display()
        );
    }
    // Missing, doubled and foreign shards are refused.
    let e = merge_outputs(&tmp("m2"), &shard_dirs[..2]).unwrap_err();
    assert!(
        e.is_input(),
        "missing shards are bad input, not an I/O failure"
    );
    let e = e.to_string();
    assert!(e.contains("missing") && e.contains("3/3"), "{e}");
    let e = merge_outputs(
        &tmp("m3"),
        &[
            shard_dirs[0].clone(),
            shard_dirs[0].clone(),
            shard_dirs[1].clone(),
        ],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("twice"), "{e}");
    let e = merge_outputs(&tmp("m4"), &[shard_dirs[0].clone(), whole_dir.clone()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("split into") || e.contains("twice"), "{e}");
}

/// A row whose inputs are not its point's (a `points.csv` or a journal
/// edited or damaged: one field turned to `nan`, a number changed) is
/// refused, naming the file, the point and the input; never merged or
/// resumed as data.
#[test]
fn a_damaged_row_is_refused_by_merge_and_resume() {
    let p = plan(GRID);
    let dirs: Vec<PathBuf> = (1..=2).map(|k| tmp(&format!("damaged{k}"))).collect();
    for (k, d) in (1..=2).zip(&dirs) {
        let shard = Shard {
            number: k,
            count: 2,
        };
        let rows = run(&p, d, shard, 1);
        write_outputs(d, &p, shard, &rows).unwrap();
    }
    // the second row's phi1_deg (after the point number and the subject)
    let damage = |text: &str, with: &str| {
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        let row = lines
            .iter()
            .position(|l| l.starts_with(|c: char| c.is_ascii_digit()))
            .unwrap()
            + 1;
        let mut fields: Vec<&str> = lines[row].split(',').collect();
        fields[1 + caster_sweep::Input::Phi1.index()] = with;
        lines[row] = fields.join(",");
        lines.join("\n") + "\n"
    };
    let csv = dirs[0].join("points.csv");
    let clean = std::fs::read_to_string(&csv).unwrap();
    for with in ["nan", "12.5"] {
        std::fs::write(&csv, damage(&clean, with)).unwrap();
        let e = merge_outputs(&tmp("damaged-merge"), &dirs).unwrap_err();
        assert!(e.is_input());
        let e = e.to_string();
        assert!(
            e.contains("points.csv") && e.contains("phi1_deg") && e.contains("changed"),
            "{e}"
        );
    }
    std::fs::write(&csv, &clean).unwrap();
    assert!(merge_outputs(&tmp("clean-merge"), &dirs).is_ok());

    let journal = dirs[0].join(JOURNAL_FILE);
    let text = std::fs::read_to_string(&journal).unwrap();
    std::fs::write(&journal, damage(&text, "nan")).unwrap();
    let cancel = AtomicBool::new(false);
    let e = run_sweep(
        &p,
        &RunOptions {
            shard: Shard {
                number: 1,
                count: 2,
            },
            threads: 1,
            out_dir: &dirs[0],
            fresh: false,
            cancel: &cancel,
        },
        &mut |_, _, _| {},
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains(JOURNAL_FILE) && e.contains("phi1_deg") && e.contains("--fresh"),
        "{e}"
    );
}

#[test]
fn an_engine_point_is_the_scene_caster_run_runs() {
    let p = plan(ENGINE);
    assert_eq!(p.group_size(), 2);
    let rows = run(&p, &tmp("engine"), Shard::WHOLE, 2);
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let point = p.point(r.point);
        let scene = p.scene_at(&point);
        // the scene file it writes reads back as the same scene
        let text = p.scene_toml(&point).unwrap();
        assert_eq!(Scene::from_toml_str(&text, "point.toml").unwrap(), scene);
        let report = run_scene("point", &scene);
        assert_eq!(
            r.status,
            if report.passed {
                Status::Ok
            } else {
                Status::Failed
            }
        );
        assert_eq!(
            r.get(Column::SimRel).map(f64::to_bits),
            report.impulse_rel_error.map(f64::to_bits)
        );
        assert_eq!(
            r.get(Column::TwoMassRel).map(f64::to_bits),
            report.two_mass_rel_error.map(f64::to_bits)
        );
        assert_eq!(
            r.get(Column::SimTwist).map(f64::to_bits),
            report.twist_rel_error.map(f64::to_bits)
        );
        assert!(report.passed, "{:?}", report.failures);
    }
    // a cache shared by the group's points: one settle per configuration
    let cache = RestCache::<RapierMultibody>::for_subject(4);
    for i in 0..4 {
        let _ = caster_registry::run_scene_cached("p", &p.scene_at(&p.point(i)), &cache);
    }
    assert_eq!((cache.misses(), cache.hits()), (2, 2));
}

/// A sweep runs on the subject its `engine.subject` names, a measured one
/// at its best profile: each engine row is that subject's scene report,
/// bit for bit; a subject that cannot run here is refused at the key
/// before any point runs.
#[test]
fn a_sweep_runs_on_the_subject_its_engine_table_names() {
    let p = plan(&format!("{ENGINE}subject = \"rapier-impulse-joints\"\n"));
    assert_eq!(p.subjects(), ["rapier-impulse-joints"]);
    assert_eq!(plan(ENGINE).subjects(), ["rapier-multibody"]);
    let rows = run(&p, &tmp("engine-impulse"), Shard::WHOLE, 2);
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let scene = p.scene_at(&p.point(r.point));
        let best = caster_registry::profiles::for_subject(
            &scene,
            "rapier-impulse-joints",
            caster_registry::Profile::Best,
        )
        .unwrap();
        let report = caster_registry::run_scene_as("point", &best, "rapier-impulse-joints");
        assert_eq!(report.subject, "rapier-impulse-joints");
        assert_eq!(report.profile.profile, caster_registry::Profile::Best);
        assert_eq!(
            r.get(Column::SimRel).map(f64::to_bits),
            report.impulse_rel_error.map(f64::to_bits)
        );
        let multibody = run_scene("point", &scene);
        assert_ne!(
            r.get(Column::SimRel).map(f64::to_bits),
            multibody.impulse_rel_error.map(f64::to_bits),
            "the row is the multibody's"
        );
    }
    let here = caster_registry::subjects();
    // A subject that runs only when named is not in `here`, yet runs.
    for name in caster_registry::KNOWN_SUBJECTS
        .iter()
        .filter(|n| !here.contains(n) && !caster_registry::NAMED_ONLY.contains(n))
    {
        let e = err(&format!("{ENGINE}subject = \"{name}\"\n"));
        assert!(e.contains("engine.subject") && e.contains(name), "{e}");
    }
}

/// The subject axis: one sweep file runs every point on each subject it
/// names, subject-major; each subject's rows are exactly the rows of the
/// same sweep run on that subject alone (point numbers offset by the
/// subject's block), the summary breaks every metric down by subject with
/// its name, heat maps come one set per subject, shards and merges work as
/// for any axis, and a bad subject axis is refused at its key.
#[test]
fn a_subject_axis_runs_each_subject_as_its_own_sweep_would() {
    const BOTH: &str = "subject = [\"rapier-impulse-joints\", \"rapier-multibody\"]\n";
    let text = ENGINE.replacen("[axes]\n", &format!("[axes]\n{BOTH}"), 1);
    let p = plan(&text);
    assert_eq!(p.subjects(), ["rapier-impulse-joints", "rapier-multibody"]);
    assert_eq!(p.total, 8);
    let rows = run(&p, &tmp("subject-axis"), Shard::WHOLE, 2);
    assert_eq!(rows.len(), 8);
    for (k, subject) in p.subjects().into_iter().enumerate() {
        let alone = if subject == "rapier-multibody" {
            plan(ENGINE)
        } else {
            plan(&format!("{ENGINE}subject = \"{subject}\"\n"))
        };
        let own = run(
            &alone,
            &tmp(&format!("subject-alone-{subject}")),
            Shard::WHOLE,
            1,
        );
        for r in &own {
            let mine = &rows[k * 4 + r.point as usize];
            assert_eq!(p.point(mine.point).subject, subject);
            for column in Column::ALL {
                if column == Column::Input(caster_sweep::Input::Subject) {
                    continue;
                }
                assert_eq!(
                    mine.get(column).map(f64::to_bits),
                    r.get(column).map(f64::to_bits),
                    "{subject} point {}: {}",
                    r.point,
                    column.name()
                );
            }
            // the point re-runs as a scene on its own subject
            let scene = p.scene_at(&p.point(mine.point));
            assert_eq!(
                scene.engine.subject.name().unwrap_or("rapier-multibody"),
                subject
            );
        }
    }
    let s = caster_sweep::summarize(&p, Shard::WHOLE, &rows).unwrap();
    let labels: Vec<_> = s
        .by_value
        .iter()
        .filter(|b| b.axis == "subject")
        .map(|b| (b.label, b.points))
        .collect();
    assert_eq!(
        labels,
        [
            (Some("rapier-impulse-joints"), 4),
            (Some("rapier-multibody"), 4)
        ]
    );
    let maps = caster_sweep::heat_maps(&p, &rows);
    assert!(!maps.is_empty());
    assert!(
        maps.iter()
            .all(|(name, _)| name.ends_with("@rapier-impulse-joints.svg")
                || name.ends_with("@rapier-multibody.svg")),
        "{:?}",
        maps.iter().map(|m| &m.0).collect::<Vec<_>>()
    );
    // two shards, merged: the same rows
    let (a, b) = (tmp("subject-shard-a"), tmp("subject-shard-b"));
    let mut merged = run(&p, &a, "1/2".parse().unwrap(), 1);
    merged.extend(run(&p, &b, "2/2".parse().unwrap(), 1));
    merged.sort_by_key(|r| r.point);
    assert_eq!(merged.len(), rows.len());
    for (x, y) in merged.iter().zip(&rows) {
        assert_eq!(x.to_csv_line(), y.to_csv_line());
    }
    for (bad, says) in [
        (
            "subject = [\"no-such-engine\"]\n",
            "axes.subject takes `no-such-engine`",
        ),
        ("subject = []\n", "axes.subject is empty"),
        (
            "subject = [\"rapier-multibody\", \"rapier-multibody\"]\n",
            "names `rapier-multibody` twice",
        ),
    ] {
        let e = err(&ENGINE.replacen("[axes]\n", &format!("[axes]\n{bad}"), 1));
        assert!(e.contains(says), "{e}");
    }
    let e = err(&format!("{text}subject = \"rapier-multibody\"\n"));
    assert!(e.contains("both name the subject"), "{e}");
    let e = err(&format!("{GRID}subject = \"rapier-multibody\"\n"));
    assert!(e.contains("compare = \"analytic\" runs no engine"), "{e}");
}

/// The impulse is linear in the approach velocity (Eq. 62), so relative
/// errors cannot depend on the speed: the summary's per-value breakdown
/// shows the same worst error at 0.5 and 1 m/s, and different ones at the
/// two incidences (the effective mass depends on the contact normal).
#[test]
fn the_per_value_breakdown_shows_relative_errors_independent_of_speed() {
    let p = plan(GRID);
    let rows = run(&p, &tmp("breakdown"), Shard::WHOLE, 2);
    let s = caster_sweep::summarize(&p, Shard::WHOLE, &rows).unwrap();
    let worst = |axis: &str, value: f64| {
        let b = s
            .by_value
            .iter()
            .find(|b| b.axis == axis && b.value == value)
            .unwrap();
        assert_eq!(b.points, 24);
        b.metrics
            .iter()
            .find(|m| m.name == "incomplete_rel_error")
            .unwrap()
            .abs_max
            .unwrap()
    };
    let (slow, fast) = (worst("speed_m_per_s", 0.5), worst("speed_m_per_s", 1.0));
    assert!(
        (slow - fast).abs() < SPEED_INDEPENDENCE_ABS,
        "{slow} vs {fast}"
    );
    let (head_on, oblique) = (worst("incidence_deg", 0.0), worst("incidence_deg", 30.0));
    assert!(
        (head_on - oblique).abs() > INCIDENCE_DEPENDENCE_ABS,
        "{head_on} vs {oblique}"
    );
    assert!(
        s.by_value.iter().all(|b| b.axis != "phi1_deg"),
        "steering angles are mapped, not broken down"
    );
}
