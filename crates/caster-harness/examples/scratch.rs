use caster_harness::*;
fn main() {
    let extra = std::env::var("EXTRA").unwrap_or_default().replace("\\n", "\n");
    for (phi, dir, inc) in [([0.0,0.0,0.0], 0.0, 0.0), ([45.0,45.0,45.0], 0.0, 30.0), ([240.0,120.0,0.0], 90.0, 0.0), ([60.0,135.0,315.0], 45.0, -30.0)] {
        for (e, mode) in [(0.0, ""), (0.8, "harness"), (0.8, "engine")] {
            let modeline = if mode.is_empty() { String::new() } else { format!("restitution_mode = \"{mode}\"\n") };
            let text = format!("description = \"x\"\n[approach]\nphi_deg = [{}, {}, {}]\nspeed_m_per_s = 1.0\ndirection_deg = {dir}\n[wall]\nincidence_deg = {inc}\nrestitution = {e}\n{modeline}{extra}", phi[0], phi[1], phi[2]);
            let scene = Scene::from_toml_str(&text, "x").unwrap();
            let t = std::time::Instant::now();
            let r = run_scene("x", &scene);
            let s = r.sim.as_ref();
            println!("{phi:?} dir {dir} inc {inc} e {e} {mode:8} pass {} J_sim {:.5} J_exact {:.5} err {:+.4}% 2mass {:+.4}% twist {:.4}% mom {:+.4}% eeff {:.4} steps {} slip {:.2e} ({:.1} ms) {:?}",
                r.passed, s.map_or(f64::NAN, |s| s.impulse_n_s), r.analytic.as_ref().map_or(f64::NAN, |a| a.impulse_n_s),
                r.impulse_rel_error.unwrap_or(f64::NAN)*100.0, r.two_mass_rel_error.unwrap_or(f64::NAN)*100.0, r.twist_rel_error.unwrap_or(f64::NAN)*100.0, r.momentum_rel_error.unwrap_or(f64::NAN)*100.0,
                s.map_or(f64::NAN, |s| s.effective_restitution), s.map_or(0, |s| s.impact_steps), s.map_or(f64::NAN, |s| s.max_slip_during_impact_m_per_s), t.elapsed().as_secs_f64()*1e3, r.failures);
            if std::env::var("DETAIL").is_ok() { println!("   pre {:?} post sim {:?} exact {:?} phi_pre {:?}", s.map(|s| s.twist_before), s.map(|s| s.twist_after), r.analytic.as_ref().map(|a| a.twist_after), s.map(|s| s.phi_before_deg)); }
        }
    }
}
#[allow(dead_code)]
fn detail() {}
