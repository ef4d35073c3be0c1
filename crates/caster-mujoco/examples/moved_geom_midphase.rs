//! The smallest reproduction of MuJoCo's midphase missing a world geom that
//! was moved after compiling (`docs/upstream/mujoco-moved-geom-midphase.md`):
//! a free body slides at 1 m/s, no gravity, towards a box that was
//! compiled far away and then moved in front of it through `geom_pos`.
//!
//! The world body has two geoms (a floor far below and the box): MuJoCo's
//! midphase prunes the pairs with the bounding boxes it compiled, where the
//! box was, and the sliding body passes through it, whether it carries one
//! sphere or two. With the midphase disabled it stops at the box.
//!
//! `cargo run -p caster-mujoco --features mujoco --example moved_geom_midphase`

use mujoco_rs::prelude::*;

/// The body's speed towards the box (m/s) and how long it slides (s).
pub const SPEED_M_PER_S: f64 = 1.0;
/// Simulated time (s): the box's face is 0.45 m ahead, met after 0.35 s.
pub const DURATION_S: f64 = 1.0;
/// Whether the box is compiled turned a quarter about z (the harness parks its wall so).
const TURNED: bool = false;

/// The scene: a floor far below, a box parked far away, and a free body of
/// one or two spheres (the second beside the first).
fn xml(two_geoms: bool, turned: bool) -> String {
    let quat = if turned {
        r#"quat="0.7071067811865476 0 0 0.7071067811865476""#
    } else {
        ""
    };
    let second = if two_geoms {
        r#"<geom name="b" type="sphere" size="0.1" pos="0 -0.05 0" mass="1"/>"#
    } else {
        ""
    };
    format!(
        r#"<mujoco>
  <option timestep="0.001" gravity="0 0 0"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" pos="0 0 -10"/>
    <geom name="box" type="box" size="0.05 1 1" pos="0 0 -100" {quat}/>
    <body name="slider">
      <freejoint/>
      <geom name="a" type="sphere" size="0.1" pos="0 0.05 0" mass="1"/>
      {second}
    </body>
  </worldbody>
</mujoco>"#
    )
}

/// What one run shows.
#[derive(Debug, Clone, Copy)]
pub struct Outcome {
    /// Steps with at least one contact.
    pub steps_in_contact: usize,
    /// The body's velocity along the box's normal at the end (m/s).
    pub final_speed_m_per_s: f64,
}

/// Slide the body at the box moved 0.5 m ahead of it.
///
/// # Errors
/// MuJoCo refusing the model (its message).
pub fn run(two_geoms: bool, midphase: bool) -> Result<Outcome, String> {
    let mut model = MjModel::from_xml_string(&xml(two_geoms, TURNED)).map_err(|e| e.to_string())?;
    let boxed = model
        .name_to_id(MjtObjBase::mjOBJ_GEOM, "box")
        .ok_or("no box geom")?;
    model.geom_pos_mut()[boxed] = [0.5, 0.0, 0.0];
    if !midphase {
        model.opt_mut().disableflags |= MjtDisableBit::mjDSBL_MIDPHASE as i32;
    }
    let mut data = MjData::new(Box::new(model));
    data.qvel_mut()[0] = SPEED_M_PER_S;
    let mut steps_in_contact = 0;
    for _ in 0..(DURATION_S / 0.001) as usize {
        data.step();
        if data.ncon() > 0 {
            steps_in_contact += 1;
        }
    }
    Ok(Outcome {
        steps_in_contact,
        final_speed_m_per_s: data.qvel()[0],
    })
}

#[cfg_attr(
    test,
    expect(
        dead_code,
        reason = "a test that includes this file has its own entry points"
    )
)]
fn main() -> Result<(), String> {
    println!("| geoms on the sliding body | midphase | steps in contact | speed after 1 s (m/s) |");
    println!("|---|---|---|---|");
    for two in [false, true] {
        for midphase in [true, false] {
            let o = run(two, midphase)?;
            println!(
                "| {} | {} | {} | {:+.4} |",
                if two { 2 } else { 1 },
                if midphase { "on (default)" } else { "off" },
                o.steps_in_contact,
                o.final_speed_m_per_s
            );
        }
    }
    Ok(())
}
