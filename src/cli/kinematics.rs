//! `ballpass kinematics`: cage speed, BPF and the defect frequencies at a speed.

use std::process::ExitCode;

use anyhow::Result;

use super::{check_rpm, print_json};
use crate::physics::kinematics::Kinematics;
use crate::scenario::Scenario;

pub(super) fn run(s: &Scenario, rpm: Option<f64>, json_out: bool) -> Result<ExitCode> {
    let rpm = rpm.unwrap_or(s.shaft_speed_rpm);
    check_rpm("--rpm", rpm)?;
    let k = Kinematics::new(&s.assembly.geometry);
    let outer = s.assembly.outer_race_speed_rpm;
    let f = k.frequencies(rpm, outer);
    if json_out {
        return print_json(&crate::report::kinematics(s, rpm));
    }
    println!(
        "{} at {rpm} rpm (outer race {} rpm), γ = D/d_m cos α = {:.5}",
        s.name, outer, k.gamma
    );
    println!("  shaft       f_s  = {:9.3} Hz", f.shaft_hz);
    println!("  cage (FTF)  f_c  = {:9.3} Hz   (Eq. 7)", f.ftf_hz);
    println!("  ball pass   BPF  = {:9.3} Hz   (Eq. 6, Z f_c)", f.bpf_hz);
    println!("  outer race  BPFO = {:9.3} Hz", f.bpfo_hz);
    println!("  inner race  BPFI = {:9.3} Hz", f.bpfi_hz);
    println!(
        "  ball spin   BSF  = {:9.3} Hz   (a ball defect: 2·BSF = {:.3} Hz)",
        f.bsf_hz,
        2.0 * f.bsf_hz
    );
    Ok(ExitCode::SUCCESS)
}
