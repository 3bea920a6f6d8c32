#!/usr/bin/env bash
# Bad-input suite: hostile inputs fed to the granpack binary. Each case must exit 2
# within 30 s, name the input file and the field in its message, not crash (no signal, no
# sanitizer report) and leave a pre-existing output file byte for byte as it was.
# Cases listed in KNOWN_FAILING.txt (defects owned by other layers) are skipped and
# reported. Usage: run.sh GRANPACK_BINARY [CASE_REGEX]
set -uo pipefail
G="$(realpath "$1")"
FILTER="${2:-.}"
HERE="$(cd "$(dirname "$0")" && pwd)"
PY=/usr/bin/python3
[[ -x $PY ]] || PY=python3
W="$(mktemp -d "${TMPDIR:-/tmp}/granpack_badinput.XXXXXX")"
trap 'rm -rf "$W"' EXIT
cd "$W"

$PY "$HERE/make_inputs.py" "$W" text || { echo "badinput: cannot write the inputs"; exit 1; }
"$G" convert base.xyz base.h5 >/dev/null || { echo "badinput: cannot convert base.xyz"; exit 1; }
have_h5py=1
$PY "$HERE/make_inputs.py" "$W" h5 2>h5py.err || { have_h5py=0; echo "badinput: no h5py, HDF5 forgeries skipped: $(tail -1 h5py.err)"; }
cat > recipe_ok.toml <<'TOML'
name = "tiny"
[parameters]
mu = 0.0
[[stage]]
kind = "lattice"
phi = 0.45
TOML

mapfile -t KNOWN < <(grep -v '^#' "$HERE/KNOWN_FAILING.txt" | grep -v '^\s*$' | awk '{print $1}')
pass=0 fail=0 skip=0
failed=() skipped=()

is_known() {
  local k
  for k in "${KNOWN[@]}"; do [[ $k == "$1" ]] && return 0; done
  return 1
}

# case NAME FILE FIELD -- ARGS...   (FILE: must appear in stderr; FIELD: a fixed string that
# must appear too; the output out.* named in ARGS is pre-created and must stay unchanged)
case_() {
  local name=$1 file=$2 field=$3
  shift 4
  [[ $name =~ $FILTER ]] || return 0
  if is_known "$name"; then
    skip=$((skip + 1)); skipped+=("$name")
    return 0
  fi
  if [[ $file == *.h5 && $have_h5py == 0 && ! -e $file ]]; then
    skip=$((skip + 1)); skipped+=("$name(no h5py)")
    return 0
  fi
  local out="" a
  for a in "$@"; do [[ $a == out.* ]] && out=$a; done
  [[ -n $out ]] && printf 'pre-existing output of %s\n' "$name" >"$out"
  local sum_before=""
  [[ -n $out ]] && sum_before=$(sha256sum "$out")
  local rc=0
  timeout 30 "$G" "$@" >"$name.stdout" 2>"$name.stderr" || rc=$?
  local why=""
  if ((rc == 124)); then why="hung (killed after 30 s)"
  elif ((rc > 128)); then why="crashed (signal $((rc - 128)))"
  elif ((rc != 2)); then why="exit $rc, expected 2"
  fi
  if [[ -z $why ]] && grep -qE 'Sanitizer|runtime error:' "$name.stderr"; then why="sanitizer report"; fi
  if [[ -z $why ]] && ! grep -qF -- "$file" "$name.stderr"; then why="message does not name the file $file"; fi
  if [[ -z $why && -n $field ]] && ! grep -qF -- "$field" "$name.stderr"; then why="message does not name '$field'"; fi
  if [[ -z $why && -n $out ]]; then
    if [[ ! -e $out ]]; then why="the pre-existing output $out was removed"
    elif [[ $(sha256sum "$out") != "$sum_before" ]]; then why="the pre-existing output $out was changed"; fi
  fi
  if [[ -z $why ]]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1)); failed+=("$name: $why: $(head -c 300 "$name.stderr" | tr '\n' ' ')")
  fi
  # a failed prepare may leave OUT.checkpoint.h5: the next case starts clean
  rm -f out.* ./*.checkpoint.h5
}

# warn_ NAME FILE PHRASE -- ARGS...: an input that is usable but suspicious: exit 0 within 30 s,
# no sanitizer report, and a "warning" on stderr naming FILE and containing PHRASE.
warn_() {
  local name=$1 file=$2 phrase=$3
  shift 4
  [[ $name =~ $FILTER ]] || return 0
  if [[ $file == *.h5 && $have_h5py == 0 && ! -e $file ]]; then
    skip=$((skip + 1)); skipped+=("$name(no h5py)")
    return 0
  fi
  local rc=0 why=""
  timeout 30 "$G" "$@" >"$name.stdout" 2>"$name.stderr" || rc=$?
  if ((rc == 124)); then why="hung (killed after 30 s)"
  elif ((rc != 0)); then why="exit $rc, expected 0 with a warning"
  elif grep -qE 'Sanitizer|runtime error:' "$name.stderr"; then why="sanitizer report"
  elif ! grep -q "warning: .*$file" "$name.stderr"; then why="no warning naming $file"
  elif ! grep -qF -- "$phrase" "$name.stderr"; then why="the warning does not say '$phrase'"
  fi
  if [[ -z $why ]]; then pass=$((pass + 1))
  else fail=$((fail + 1)); failed+=("$name: $why: $(head -c 300 "$name.stderr" | tr '\n' ' ')"); fi
  rm -f out.* ./*.checkpoint.h5
}

# ---- HDF5 packing file (defect 1: shapes and types; defects 2, 7: impossible packings)
case_ h5_kappa_array kappa_array.h5 material@kappa -- convert kappa_array.h5 out.xyz
case_ h5_time_array time_array.h5 @time -- convert time_array.h5 out.xyz
case_ h5_format_array format_array.h5 @format -- convert format_array.h5 out.xyz
case_ h5_kappa_string kappa_string.h5 material@kappa -- convert kappa_string.h5 out.xyz
case_ h5_steps_float steps_float.h5 @steps -- convert steps_float.h5 out.xyz
case_ h5_stage_float stage_float.h5 progress@stage -- convert stage_float.h5 out.xyz
case_ h5_seed_float seed_float.h5 @seed -- analyze seed_float.h5
case_ h5_radius_rank3 radius_rank3.h5 particles/radius -- convert radius_rank3.h5 out.xyz
case_ h5_position_rank3 position_rank3.h5 particles/position -- analyze position_rank3.h5
case_ h5_position_cols4 position_cols4.h5 particles/position -- convert position_cols4.h5 out.xyz
case_ h5_velocity_rows velocity_rows.h5 particles/velocity -- convert velocity_rows.h5 out.xyz
case_ h5_pairs_float pairs_float.h5 contacts/pairs -- analyze pairs_float.h5
case_ h5_pos_nan pos_nan.h5 particles/position -- analyze pos_nan.h5
case_ h5_pos_inf pos_inf.h5 particles/position -- convert pos_inf.h5 out.dump
case_ h5_pos_far pos_far.h5 particles/position -- analyze pos_far.h5
case_ h5_vel_nan pos_nan.h5 particles/position -- convert pos_nan.h5 out.xyz
case_ h5_convert_vel_nan vel_nan.h5 particles/velocity -- convert vel_nan.h5 out.xyz
case_ h5_omega_inf omega_inf.h5 particles/angular_velocity -- convert omega_inf.h5 out.data
case_ h5_L_inf L_inf.h5 cell/L -- analyze L_inf.h5
case_ h5_L_tiny L_tiny.h5 cell/L -- analyze L_tiny.h5
case_ h5_L_neg L_neg.h5 cell/L -- convert L_neg.h5 out.xyz
case_ h5_L_nan L_nan.h5 cell/L -- convert L_nan.h5 out.xyz
case_ h5_R_inf R_inf.h5 particles/radius -- analyze R_inf.h5
case_ h5_R_huge R_huge.h5 particles/radius -- analyze R_huge.h5
case_ h5_R_zero R_zero.h5 particles/radius -- convert R_zero.h5 out.xyz
case_ h5_kappa_nan kappa_nan.h5 material@kappa -- analyze kappa_nan.h5
case_ h5_mu_neg mu_neg.h5 material@mu -- analyze mu_neg.h5
case_ h5_zeta_inf zeta_inf.h5 material@zeta -- convert zeta_inf.h5 out.xyz
case_ h5_n0 n0.h5 "n = 0" -- analyze n0.h5
case_ h5_no_position no_position.h5 particles/position -- convert no_position.h5 out.xyz
case_ h5_pairs_range pairs_range.h5 contacts/pairs -- analyze pairs_range.h5
case_ h5_normal_force_nan normal_force_nan.h5 contacts/normal_force -- analyze normal_force_nan.h5
case_ h5_truncated truncated.h5 "" -- analyze truncated.h5
case_ h5_not_hdf5 not_hdf5.h5 "not an HDF5 file" -- convert not_hdf5.h5 out.xyz
case_ h5_missing missing.h5 "no such file" -- analyze missing.h5
case_ h5_prepare_from_nan pos_nan.h5 particles/position -- prepare C --from pos_nan.h5 --n 108 --out out.h5 -q
case_ h5_divalent_L_inf L_inf.h5 cell/L -- divalent-test L_inf.h5
# defect 7: impossible geometry refused, suspicious geometry flagged, stale contacts rebuilt
case_ h5_one_point one_point.h5 particles/position -- analyze one_point.h5
case_ h5_crushed crushed.h5 particles/position -- convert crushed.h5 out.xyz
warn_ h5_squeezed squeezed.h5 "of the smaller radius" -- analyze squeezed.h5
warn_ h5_squeezed_contacts squeezed.h5 "rebuilt" -- analyze squeezed.h5
warn_ h5_contacts_moved contacts_moved.h5 "disagree with the positions" -- analyze contacts_moved.h5
# ---- LAMMPS dump (defects 2, 7)
case_ dump_pos_nan pos_nan.dump position -- analyze pos_nan.dump
case_ dump_pos_inf pos_inf.dump position -- convert pos_inf.dump out.xyz
case_ dump_pos_far pos_far.dump position -- analyze pos_far.dump
case_ dump_n0 n0.dump "no atoms" -- analyze n0.dump
case_ dump_dup_ids dup_ids.dump "atom id 1 appears twice" -- analyze dup_ids.dump
case_ dump_R_inf R_inf.dump radius -- analyze R_inf.dump
case_ dump_R_huge R_huge.dump particles/radius -- analyze R_huge.dump
case_ dump_R_zero R_zero.dump radius -- convert R_zero.dump out.xyz
case_ dump_R_neg R_neg.dump radius -- convert R_neg.dump out.xyz
case_ dump_box_tiny box_tiny.dump "box [0, 1e-300]" -- analyze box_tiny.dump
case_ dump_box_overflow box_overflow.dump cell/L -- convert box_overflow.dump out.xyz
case_ dump_truncated truncated.dump "atom line has 3 columns" -- analyze truncated.dump
# ---- LAMMPS data
case_ data_pos_nan pos_nan.data "'nan' is not finite" -- convert pos_nan.data out.xyz
case_ data_pos_inf pos_inf.data "'inf' is not finite" -- convert pos_inf.data out.xyz
case_ data_pos_far pos_far.data "z = 1e+300" -- convert pos_far.data out.xyz
case_ data_n0 n0.data "n = 0" -- convert n0.data out.xyz
case_ data_dup_ids dup_ids.data "atom id 1 appears twice" -- convert dup_ids.data out.xyz
case_ data_diam_inf diam_inf.data diameter -- convert diam_inf.data out.h5
case_ data_diam_huge diam_huge.data particles/radius -- convert diam_huge.data out.h5
case_ data_box_tiny box_tiny.data "box [0, 1e-300]" -- convert box_tiny.data out.h5
# ---- extended XYZ
case_ xyz_pos_nan pos_nan.xyz "'nan' is not finite" -- convert pos_nan.xyz out.h5
case_ xyz_pos_far pos_far.xyz "position y" -- convert pos_far.xyz out.h5
case_ xyz_n0 n0.xyz "n = 0" -- convert n0.xyz out.h5
case_ xyz_R_huge R_huge.xyz particles/radius -- convert R_huge.xyz out.h5
case_ xyz_R_inf R_inf.xyz radius -- convert R_inf.xyz out.h5
case_ xyz_lattice_inf lattice_inf.xyz "lattice component" -- convert lattice_inf.xyz out.h5
case_ xyz_lattice_tiny lattice_tiny.xyz "Lattice [0, 1e-300]" -- convert lattice_tiny.xyz out.h5
case_ xyz_vel_nan vel_nan.xyz velocity -- convert vel_nan.xyz out.h5
# ---- outputs, recipes and options (mostly defects of other layers)
# a prepared packing, made only when a case that needs it is not known to fail
if { ! is_known out_equals_input && [[ out_equals_input =~ $FILTER ]]; } ||
   { ! is_known opt_from_n_mismatch && [[ opt_from_n_mismatch =~ $FILTER ]]; }; then
  "$G" prepare A --n 108 --seed 1 --out same.h5 -q >/dev/null 2>&1 || cp base.h5 same.h5
fi
[[ -e same.h5 ]] || cp base.h5 same.h5
case_ out_equals_input same.h5 "--out" -- prepare C --from same.h5 --out same.h5 --n 108 -q
case_ convert_out_equals_input same.h5 "same.h5" -- convert same.h5 same.h5
for spec in "dt_factor_0:dt_factor:dt_factor = 0.0" "skin_negative:skin:skin = -1.0" \
            "P_inf:P_kPa:P_kPa = inf" "state_5:state:state = 5" "zeta_huge:zeta:zeta = 1e308" \
            "dt_factor_5:dt_factor:dt_factor = 5.0"; do
  IFS=: read -r cname cfield cline <<<"$spec"
  printf 'name = "bad"\n[parameters]\n%s\n[[stage]]\nkind = "lattice"\nphi = 0.45\n[[stage]]\nkind = "melt"\n[[stage]]\nkind = "to_md"\n[[stage]]\nkind = "equilibrate"\n' "$cline" >"recipe_$cname.toml"
  case_ "recipe_$cname" "recipe_$cname.toml" "$cfield" -- prepare "recipe_$cname.toml" --n 108 --max-time 20 --out out.h5 -q
done
# defect 5: a stage-level material field out of range (it used to give files analyze refused)
printf 'name = "bad"\n[[stage]]\nkind = "lattice"\nphi = 0.45\n[[stage]]\nkind = "melt"\n[[stage]]\nkind = "to_md"\n[[stage]]\nkind = "equilibrate"\nmu = -0.3\n' >recipe_stage_mu.toml
case_ recipe_stage_mu recipe_stage_mu.toml mu -- prepare recipe_stage_mu.toml --n 108 --out out.h5 -q
printf 'name = "bad"\n[[stage]]\nkind = "lattice"\nphi = 0.9\n' >recipe_phi_range.toml
case_ recipe_phi_range recipe_phi_range.toml phi -- prepare recipe_phi_range.toml --n 108 --out out.h5 -q
printf 'name = "bad"\n[[stage]]\nkind = "lattice"\nphi = 0.45\n[[stage]]\nkind = "melt"\n[[stage]]\nkind = "mix"\ncollisions = -1\n' >recipe_mix_negative.toml
case_ recipe_mix_negative recipe_mix_negative.toml collisions -- prepare recipe_mix_negative.toml --n 108 --out out.h5 -q
printf 'name = "bad\n' >recipe_syntax.toml
case_ recipe_syntax recipe_syntax.toml "recipe_syntax.toml:1" -- prepare recipe_syntax.toml --n 108 --out out.h5 -q
printf 'name = "bad"\n[[stage]]\nkind = "teleport"\n' >recipe_unknown_stage.toml
case_ recipe_unknown_stage recipe_unknown_stage.toml teleport -- prepare recipe_unknown_stage.toml --n 108 --out out.h5 -q
# pressure_path: a negative pressure, an empty list, no list; line 5 is the list.
for pcase in "negative:[10, -3, 10]" "empty:[]" "string:\"10\""; do
  pname=${pcase%%:*} plist=${pcase#*:}
  printf 'name = "bad"\nsource = "A"\n[[stage]]\nkind = "pressure_path"\npressures = %s\n' "$plist" >"recipe_path_$pname.toml"
  case_ "recipe_path_$pname" "recipe_path_$pname.toml" "recipe_path_$pname.toml:5: field 'pressures'" -- prepare "recipe_path_$pname.toml" --n 108 --from base.h5 --out out.h5 -q
done
printf 'name = "bad"\nsource = "A"\n[[stage]]\nkind = "pressure_path"\n' >recipe_path_missing.toml
case_ recipe_path_missing recipe_path_missing.toml "field 'pressures': missing" -- prepare recipe_path_missing.toml --n 108 --from base.h5 --out out.h5 -q
case_ opt_n_4 "--n" "--n" -- prepare A --n 4 --out out.h5 -q
case_ opt_dc_0 "--dc" "positive" -- analyze base.h5 --dc 0
case_ opt_tolerance_negative "--tolerance" ">= 0" -- analyze base.h5 --tolerance -1
case_ opt_checkpoint_negative "--checkpoint-every" "--checkpoint-every" -- prepare A --n 108 --checkpoint-every -1 --out out.h5 -q
case_ opt_seed_negative "--seed" "--seed" -- prepare A --n 108 --seed -1 --out out.h5 -q
case_ opt_mu_word "--mu" "--mu" -- prepare A --n 108 --mu lots --out out.h5 -q
case_ opt_zeta_negative "--zeta" "--zeta" -- prepare A --n 108 --zeta -1 --out out.h5 -q
case_ opt_out_dir "." "--out" -- prepare A --n 108 --out . -q
case_ opt_from_n_mismatch same.h5 "--n" -- prepare C --from same.h5 --n 500 --out out.h5 -q
# defects 3, 4: runs that cannot converge or that blow up stop at once, naming the cause
case_ opt_zeta_0 "zeta = 0" "no equilibrium can be reached" -- prepare A --n 108 --zeta 0 --out out.h5 -q
case_ opt_mu_inf_zeta_0 "zeta = 0" "mu = inf" -- prepare D --n 108 --mu inf --zeta 0 --out out.h5 -q
case_ opt_kappa_1 "blew up" "overlap" -- prepare A --n 108 --kappa 1 --out out.h5 -q
case_ opt_P_huge "blew up" "kappa" -- prepare A --n 108 --P 1e7 --out out.h5 -q
warn_ opt_P_high "kappa" "small-deflection" -- prepare A --n 108 --P 3e5 --out out.h5 -q
case_ opt_dt_factor_half "--dt-factor" "(0, 0.3]" -- prepare A --n 108 --dt-factor 0.5 --out out.h5 -q
case_ opt_cell_mass_factor_0 "--cell-mass-factor" "(0, inf)" -- prepare A --n 108 --cell-mass-factor 0 --out out.h5 -q
case_ opt_out_unwritable "--out" "cannot write" -- prepare A --n 108 --out /proc/granpack_badinput.h5 -q
case_ opt_unknown_state "nosuchstate" "nosuchstate" -- prepare nosuchstate --out out.h5 -q
case_ opt_unknown_format "--to" "pdb" -- convert base.h5 out.xyz --to pdb
# granpack sensitivity: its --vary list is checked before any sample is made.
case_ sens_vary_unknown "--vary zetta=1" "no run parameter zetta" -- sensitivity D --vary zetta=1 --out out.sens
case_ sens_vary_range "--vary zeta=2" "zeta" -- sensitivity D --vary zeta=0.5,2 --out out.sens
case_ sens_vary_seed "--vary seed=1,2" "cannot be varied" -- sensitivity D --vary seed=1,2 --out out.sens
case_ sens_vary_empty "--vary mu=0.1,,0.2" "an empty value" -- sensitivity D --vary mu=0.1,,0.2 --out out.sens
# The environment variable that forces a contact kernel is checked before any work.
G_binary=$G
G=env
case_ env_kernel_unknown "GRANPACK_KERNEL" "expected scalar, avx2 or avx512" -- \
  GRANPACK_KERNEL=sse9 "$G_binary" prepare A --n 108 --out out.h5 -q
G=$G_binary

echo "badinput: $pass passed, $fail failed, $skip known failing (skipped; tests/badinput/KNOWN_FAILING.txt)"
for s in "${skipped[@]}"; do echo "  known failing: $s"; done
for f in "${failed[@]}"; do echo "  FAILED $f"; done
((fail == 0))
