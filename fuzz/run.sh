#!/usr/bin/env bash
# Fuzzes ballpass's scenario parser, `--set` paths and validation with cargo-fuzz (libFuzzer),
# SECONDS per target (default 600). Not part of CI: it needs nightly Rust and takes long.
#
#   rustup toolchain install nightly && cargo install cargo-fuzz
#   bash fuzz/run.sh            # 10 minutes per target
#   bash fuzz/run.sh 60 validation   # one target, one minute
#
# Prints, per target, libFuzzer's final statistics (executions, corpus) and the crashes found
# (fuzz/artifacts/TARGET/); a crash is reproduced with
#   cargo +nightly fuzz run -s none TARGET fuzz/artifacts/TARGET/crash-…
# and then, once fixed, goes into crates/ballpass-core/tests/fuzz/TARGET/ (a name that says what it found), where
# crates/ballpass-core/tests/fuzz_regressions.rs replays it through the same checks in every `cargo test`.
#
# Built without a sanitizer (-s none): ballpass is safe Rust but for the signal handling in
# src/export/interrupt.rs, which no target reaches; panics are what the targets look for, and
# the sanitizer's 2–5× slowdown would buy nothing here.
set -euo pipefail
cd "$(dirname "$0")"
SECONDS_PER_TARGET="${1:-600}"
shift || true
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then TARGETS=(scenario_toml set_overrides validation measured); fi

# Seed corpora: the shipped presets, and typical --set lines.
mkdir -p corpus/scenario_toml corpus/set_overrides corpus/validation corpus/measured
cp ../assets/presets/*.toml corpus/scenario_toml/
printf 'geometry.radial_clearance_m=5e-6\nmaterials.ball=Si3N4\n' > corpus/set_overrides/seed-1
printf 'defect.0.kind=outer\ndefect.0.depth_m=20e-6\noperation.shaft_speed_rpm=2500\n' > corpus/set_overrides/seed-2
printf 'materials.ball={youngs_modulus_pa=2e11, poisson_ratio=0.3, yield_strength_pa=1e9, density_kg_m3=7800}\n' > corpus/set_overrides/seed-3
printf 'shaft.mass_kg=-5\ncontact.model=kogut-etsion\nsolver.time_step_s=1e-12\n' > corpus/set_overrides/seed-4

# Measured records: CSV seeds, and the first 4 kB of a CWRU MAT-file from beside the repository
# (the corpus is not committed: the records stay where they are).
printf 't,x\n0,0.1\n0.0001,0.2\n0.0002,-0.1\n' > corpus/measured/seed-csv2
printf '0.1\n0.2\n-0.3\n' > corpus/measured/seed-csv1
python3 -c "import wave; w = wave.open('corpus/measured/seed-wav', 'wb'); w.setnchannels(2); w.setsampwidth(2); w.setframerate(12000); w.writeframes(bytes(range(64))); w.close()" 2>/dev/null || true
# MAT v7 (compressed), structs, cells and a matrix, as SciPy's MATLAB writer writes them.
cp ../crates/ballpass-core/tests/data/mat/seed_*.mat corpus/measured/
if [ -f ../../shared/data/cwru/normal_0_97.mat ]; then
  head -c 4096 ../../shared/data/cwru/12k_Drive_End_IR007_0_105.mat > corpus/measured/seed-mat
  tail -c 256 ../../shared/data/cwru/12k_Drive_End_IR007_0_105.mat >> corpus/measured/seed-mat-tail
fi

# A dictionary of the format's words: every key and table name in the presets and the
# key table (docs/scenario.md), the material names, the defect kinds and the contact laws.
{
  grep -ohE '^[a-z_]+ *=|^\[+[a-z_]+\]+' ../assets/presets/*.toml | sed -E 's/ *=$//' | sort -u
  { grep -ohE '^\| `[a-z_.0-9]+`' ../docs/scenario.md || true; } | sed -E 's/^\| `//; s/`$//' | sort -u
  grep -oE '^\[[A-Za-z0-9_-]+\]' ../assets/materials.toml | tr -d '[]'
  printf '%s\n' outer inner ball rectangular half-sine hertz jackson-green kogut-etsion \
    indentation flattening seed-paper '[[defect]]' '=' '.' '{' '}' '"'
} | sort -u | sed -E 's/\\/\\\\/g; s/"/\\"/g; s/.*/"&"/' > dict.txt

cargo +nightly fuzz build -s none -O 2>&1 | tail -1
for t in "${TARGETS[@]}"; do
  echo "== $t: ${SECONDS_PER_TARGET} s"
  dict=()
  if [ "$t" != validation ]; then dict=(-dict=dict.txt); fi
  cargo +nightly fuzz run -s none -O "$t" "corpus/$t" -- \
    -max_total_time="$SECONDS_PER_TARGET" -print_final_stats=1 -max_len=4096 -timeout=20 \
    "${dict[@]}" 2>&1 | grep -aE '^(stat::|#[0-9]+ *DONE)|SUMMARY|panicked at|Test unit written' || true
  n=$(find "artifacts/$t" -type f 2>/dev/null | wc -l)
  echo "== $t: $n crash file(s) in fuzz/artifacts/$t"
done
