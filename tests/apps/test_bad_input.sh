#!/usr/bin/env bash
# Bad input in every app: each case must exit with 2 exactly (not 0, not 3
# for "unstable", not 4 for I/O) and its message must name the flag, the key
# or the file. Covers NaN/Inf in every numeric flag, integer flags given text
# or negatives, ranges, flags that would be silently ignored, too many
# snapshots, too much memory, 1D tubes whose n would round the right state,
# and config files with misspelt keys, sections, duplicates, garbage, binary
# content and malformed values. A config file with every default must work.
# Nothing here runs a simulation: each case takes milliseconds.
set -u
# Usage: test_bad_input.sh BINDIR WORK [APP...] (default: every app).
bindir="$1"; work="$2"; shift 2
only=" $* "
selected() { [ "$only" = "  " ] || [[ "$only" == *" $1 "* ]]; }
rm -rf "$work"; mkdir -p "$work"
failures=0; cases=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_error APP "want1;;want2;;..." args...: exit 2, and every want (a
# fixed string) in the message; no 300-digit numbers in it either.
expect_error() {
  local app="$1" wants="$2"; shift 2
  selected "$app" || return 0
  cases=$((cases + 1))
  local out; out=$("$bindir/$app" "$@" --out "$work/bad" --quiet --no-plot 2>&1); local rc=$?
  [ $rc -eq 2 ] || fail "$app $*: exit $rc, want 2: $out"
  local low="${out,,}" want
  while [ -n "$wants" ]; do
    want="${wants%%;;*}"
    [[ "$low" == *"${want,,}"* ]] || fail "$app $*: message does not name '$want': $out"
    [ "$want" = "$wants" ] && break
    wants="${wants#*;;}"
  done
  [[ "$out" =~ [0-9]{25} ]] && fail "$app $*: a number printed in full: $out"
  [ -e "$work/bad/snapshot_0000.hdf5" ] && fail "$app $*: ran anyway"
  return 0
}
expect_ok() { # expect_ok APP args...: exit 0
  local app="$1"; shift
  selected "$app" || return 0
  cases=$((cases + 1))
  local out; out=$("$bindir/$app" "$@" --quiet --no-plot 2>&1); local rc=$?
  [ $rc -eq 0 ] || fail "$app $*: exit $rc, want 0: $out"
}

apps="sph-sod sph-brio-wu sph-ryu-jones sph-alfven-wave sph-orszag-tang sph-kelvin-helmholtz sph-turbulence
      sph-sedov sph-noh sph-gresho sph-field-loop sph-pairing sph-mhd-blast
      sph-shock-tube sph-dense-sphere sph-field-decades"
mhd_apps="sph-brio-wu sph-ryu-jones sph-alfven-wave sph-orszag-tang sph-field-loop sph-mhd-blast
          sph-field-decades"

for app in $apps; do
  selected $app || continue
  # NaN and Inf: CLI::Range used to let NaN through. Every flag in two apps,
  # a few in the others (the flags are the same code, add_common_options).
  flags="--t-end --dt-out --courant --alpha --hfact"
  case $app in sph-sod|sph-orszag-tang)
    flags="$flags --force-factor --alpha-max --decay-sigma --beta --alpha-u --alpha-u-max";; esac
  for flag in $flags; do
    expect_error $app "$flag;;not a finite number" $flag nan
    expect_error $app "$flag;;not a finite number" $flag inf
  done
  expect_error $app "--alpha-min;;not a finite number" --viscosity-switch mm97 --alpha-min nan
  expect_error $app "--alpha-u-min;;not a finite number" --conductivity-switch tp --alpha-u-min nan
  expect_error $app "--body-force;;not a finite number" --body-force 0 nan 0
  expect_error $app "--body-force;;not a finite number" --body-force 0 0 1e400
  # Ranges, printed short.
  expect_error $app "--t-end: 0 is not > 0" --t-end 0
  expect_error $app "--dt-out: -1 is not > 0" --dt-out -1
  expect_error $app "--courant: 2 is not in [1e-6, 1]" --courant 2
  expect_error $app "--hfact: 100 is not in [0, 3];;kernel's default" --hfact 100
  expect_error $app "--hfact: -1 is not in [0, 3]" --hfact -1
  expect_error $app "--t-end;;not a number" --t-end 0.1x
  # Integers.
  expect_error $app "--n: abc is not an integer" --n abc
  expect_error $app "--n: 2.5 is not an integer" --n 2.5
  expect_error $app "--n: 100000000000 is not in [1, 1000000000]" --n 100000000000
  expect_error $app "--n: 0 is not in" --n 0
  expect_error $app "--block-size: -1 is not in [0," --block-size -1
  expect_error $app "--threads: -2 is not in [0," --threads -2
  expect_error $app "--max-snapshots: 0 is not in [1," --max-snapshots 0
  # Too many snapshots, unless raised.
  expect_error $app "--dt-out 1e-300;;snapshots;;--max-snapshots 1000" --dt-out 1e-300
  expect_error $app "--dt-out 0.0001;;--max-snapshots 1000" --t-end 1 --dt-out 1e-4
  # Flags the chosen switch ignores, and min above max.
  expect_error $app "--alpha-min 0.2;;--viscosity-switch const" --viscosity-switch const --alpha-min 0.2
  expect_error $app "--alpha-max 0.5;;--viscosity-switch const" --viscosity-switch const --alpha-max 0.5
  expect_error $app "--alpha 0.5;;--viscosity-switch mm97" --viscosity-switch mm97 --alpha 0.5
  expect_error $app "--alpha-min (0.6) must not exceed --alpha-max (0.5)" --viscosity-switch cd10 --alpha-min 0.6 --alpha-max 0.5
  expect_error $app "--alpha-min (0.1, the default of mm97) must not exceed --alpha-max (0.05)" --viscosity-switch mm97 --alpha-max 0.05
  if [ $app != sph-turbulence ]; then # isothermal: every conductivity flag is refused (below)
    expect_error $app "--alpha-u-min 0.2;;--conductivity-switch const" --alpha-u-min 0.2
    expect_error $app "--alpha-u-max 0.5;;--conductivity-switch const" --alpha-u-max 0.5
    expect_error $app "--alpha-u 0.5;;--conductivity-switch price08" --conductivity-switch price08 --alpha-u 0.5
    expect_error $app "--alpha-u-min (0.6) must not exceed --alpha-u-max (0.5)" --conductivity-switch tp --alpha-u-min 0.6 --alpha-u-max 0.5
  fi
  expect_error $app "--decay-sigma 0.2;;--viscosity-switch const" --viscosity-switch const --decay-sigma 0.2

  # Config files.
  cfg="$work/$app.toml"
  printf 'viscosity-swich = "cd10"\n' > "$cfg"
  expect_error $app "$cfg:1;;unknown key 'viscosity-swich';;did you mean 'viscosity-switch'" --config "$cfg"
  printf 't-end = 0.1\n\n# a comment\nkernal = "quintic"\n' > "$cfg"
  expect_error $app "$cfg:4;;unknown key 'kernal';;did you mean 'kernel'" --config "$cfg"
  printf 'frobnicate = 3\n' > "$cfg"
  expect_error $app "$cfg:1;;unknown key 'frobnicate'" --config "$cfg"
  printf 't-end = 0.1\n[physics]\ngamma = 2\n' > "$cfg"
  expect_error $app "$cfg:2;;unknown section [physics]" --config "$cfg"
  printf 'The quick brown fox\njumps over the lazy dog.\n' > "$cfg"
  expect_error $app "$cfg:1;;not a 'key = value' line" --config "$cfg"
  head -c 4096 "$bindir/$app" > "$cfg"
  expect_error $app "$cfg;;not a text config file" --config "$cfg"
  printf 't-end = 0.01\ncourant = 0.2\nt-end = 0.02\n' > "$cfg"
  expect_error $app "$cfg:3;;key 't-end' is given twice;;line 1" --config "$cfg"
  printf 't-end = 0.01kernel = "cubic"\n' > "$cfg"
  expect_error $app "$cfg:1;;'t-end';;malformed" --config "$cfg"
  printf 'kernel = "cubic" courant = 0.2\n' > "$cfg"
  expect_error $app "$cfg:1;;'kernel';;malformed" --config "$cfg"
  printf 'kernel = "cubic\n' > "$cfg"
  expect_error $app "$cfg:1;;'kernel';;unclosed quote" --config "$cfg"
  printf 't-end =\n' > "$cfg"
  expect_error $app "$cfg:1;;'t-end';;no value" --config "$cfg"
  printf 't-end = "soon"\n' > "$cfg"
  expect_error $app "--t-end: soon is not a number" --config "$cfg"
  printf 't-end = nan\n' > "$cfg"
  expect_error $app "--t-end: nan is not a finite number" --config "$cfg"
  printf 'viscosity-switch = "const"\nalpha-min = 0.2\n' > "$cfg"
  expect_error $app "--alpha-min 0.2;;--viscosity-switch const" --config "$cfg"
  printf 'quiet\n' > "$cfg"
  expect_error $app "$cfg:1;;'quiet' has no value" --config "$cfg"

  # A config file with every default (the app's own, from a one-step run)
  # works, and so does one that sets every key it holds explicitly on top of
  # the command line's defaults.
  one_step=(--max-steps 1 --no-snapshots)
  "$bindir/$app" "${one_step[@]}" --quiet --no-plot --out "$work/defaults-$app" > /dev/null 2>&1
  [ -s "$work/defaults-$app/config.toml" ] || fail "$app: a one-step run wrote no config.toml"
  expect_ok $app --config "$work/defaults-$app/config.toml" "${one_step[@]}" --out "$work/defaults2-$app"
  # (CLI11 writes a default array as "[0,0,0]" and a given one as [0, 0, 0].)
  norm() { grep -v -e '^out=' -e '^#' "$1" | tr -d '" '; }
  cmp -s <(norm "$work/defaults-$app/config.toml") <(norm "$work/defaults2-$app/config.toml") \
    || fail "$app: config.toml from its own defaults is not a fixed point"
  expect_ok $app --t-end 1 --dt-out 5e-4 --max-snapshots 3000 --describe --out "$work/many-$app"
done

for app in $mhd_apps; do
  for flag in --alpha-b-max --clean-factor; do
    expect_error $app "$flag;;not a finite number" $flag nan
    expect_error $app "$flag;;not a finite number" $flag inf
  done
  expect_error $app "--alpha-b;;not a finite number" --resistivity-switch const --alpha-b nan
  expect_error $app "--sigma;;not a finite number" --sigma nan
  expect_error $app "--alpha-b-min 0.1;;--resistivity-switch const" --resistivity-switch const --alpha-b-min 0.1
  expect_error $app "--alpha-b 0.5;;--resistivity-switch tp13" --alpha-b 0.5
  expect_error $app "--alpha-b-min (0.5) must not exceed --alpha-b-max (0.1)" --alpha-b-min 0.5 --alpha-b-max 0.1
  expect_error $app "--sigma 0.5;;--no-cleaning" --no-cleaning --sigma 0.5
  expect_error $app "--clean-factor 2;;--no-cleaning" --no-cleaning --clean-factor 2
  expect_error $app "--clean-subcycles 4;;--no-cleaning" --no-cleaning --clean-subcycles 4
  expect_error $app "--clean-subcycles: -1 is not in [0, 1000]" --clean-subcycles -1
done

# Cleaning subcycles walk every particle at once: not with individual timesteps,
# whether chosen or an app's default.
expect_error sph-turbulence "--clean-subcycles 2;;--timesteps global;;this app's default" --clean-subcycles 2
expect_error sph-orszag-tang "--clean-subcycles 2;;--timesteps global;;not individual" --timesteps individual --clean-subcycles 2
expect_error sph-sod "--timesteps: adaptive not in {global,individual}" --timesteps adaptive

# App-specific numbers.
expect_error sph-sod "--gamma;;not a finite number" --gamma inf
expect_error sph-sod "--gamma;;not a finite number" --gamma nan
expect_error sph-sod "--gamma: 1 is not > 1" --gamma 1
expect_error sph-sod "--dim: 2 not in {1,3}" --dim 2
expect_error sph-sod "--dim: abc is not an integer" --dim abc
expect_error sph-sod "--n: 4;;--dim 3" --dim 3 --n 4
expect_error sph-sod "--n: 100;;12.5;;nearest valid --n: 96 or 104" --n 100
expect_error sph-sod "--n 900000000;;memory;;MemAvailable" --n 900000000
expect_error sph-sod "--n 100000000;;memory;;MemAvailable" --dim 3 --n 100000000
expect_error sph-brio-wu "--n: 804;;nearest valid --n: 800 or 808" --n 804
expect_error sph-ryu-jones "--n: 800;;nearest valid --n: 783 or 810" --n 800
expect_error sph-ryu-jones "--n: 801;;nearest valid --n: 800 or 805" --case 1b --n 801
expect_error sph-ryu-jones "--t-end;;not a finite number" --case 1a --t-end nan
expect_error sph-ryu-jones "--dt-out 1e-6;;--t-end 0.08;;snapshots" --case 1a --dt-out 1e-6
expect_error sph-alfven-wave "--periods;;not a finite number" --periods nan
expect_error sph-alfven-wave "--periods: 0 is not > 0" --periods 0
expect_error sph-alfven-wave "--t-end 2 and --periods 1 disagree" --t-end 2 --periods 1
expect_error sph-alfven-wave "--modes: 0 is not in [1, 64]" --modes 0
expect_error sph-alfven-wave "--t-end 1 and --periods 1 disagree;;1/--modes (2)" --modes 2 --t-end 1 --periods 1
expect_error sph-alfven-wave "--dim: 1 is not in [2, 3]" --dim 1
expect_error sph-alfven-wave "--dim: nan is not an integer" --dim nan
expect_error sph-alfven-wave "--n 1000000;;memory" --n 1000000
expect_error sph-orszag-tang "--n 1000000;;memory" --n 1000000
expect_error sph-kelvin-helmholtz "--n 1000000;;memory" --n 1000000
expect_error sph-kelvin-helmholtz "--bx 0.2;;--mhd" --bx 0.2
expect_error sph-kelvin-helmholtz "--resistivity-switch pm05;;--mhd" --resistivity-switch pm05
expect_error sph-kelvin-helmholtz "--no-cleaning;;--mhd" --no-cleaning
expect_error sph-kelvin-helmholtz "--sigma 0.5;;--mhd" --sigma 0.5
expect_error sph-kelvin-helmholtz "--bx;;not a finite number" --mhd --bx nan
expect_error sph-kelvin-helmholtz "--bx;;not a finite number" --mhd --bx inf
expect_error sph-kelvin-helmholtz "--alpha-b 0.5;;--resistivity-switch tp13" --mhd --alpha-b 0.5
printf 'bx = 0.3\n' > "$work/kh.toml"
expect_error sph-kelvin-helmholtz "--bx 0.3;;--mhd" --config "$work/kh.toml"
expect_ok sph-kelvin-helmholtz --mhd --bx 0.3 --describe --out "$work/kh-mhd"
# sph-turbulence: isothermal (no conductivity), hydro refuses the field flags,
# and the driving's own ranges.
expect_error sph-turbulence "--n 100000;;memory" --n 100000
expect_error sph-turbulence "--n: 4 is too small" --n 4
expect_error sph-turbulence "--conductivity-switch tp;;isothermal" --conductivity-switch tp
expect_error sph-turbulence "--alpha-u 1;;isothermal" --alpha-u 1
expect_error sph-turbulence "--alpha-u-max 0.5;;isothermal" --alpha-u-max 0.5
expect_error sph-turbulence "--b0 0.1;;--mhd off" --mhd off --b0 0.1
expect_error sph-turbulence "--resistivity-switch pm05;;--mhd off" --mhd off --resistivity-switch pm05
expect_error sph-turbulence "--mhd: maybe not in {on,off}" --mhd maybe
expect_error sph-turbulence "--mach: 0 is not in [0.1, 100]" --mach 0
expect_error sph-turbulence "--solenoidal-weight: 2 is not in [0, 1]" --solenoidal-weight 2
expect_error sph-turbulence "--drive-rms;;not a finite number" --drive-rms nan
expect_error sph-turbulence "--drive-update: 0 is not in [0.0001, 1]" --drive-update 0
expect_error sph-turbulence "--drive-seed: -1 is not in [0," --drive-seed -1
expect_ok sph-turbulence --n 8 --mhd off --describe --out "$work/turb-hydro"
# The stability cases and the div B guard rail.
expect_error sph-sod "--divb-limit needs an MHD scene" --divb-limit 0.5
expect_error sph-orszag-tang "--divb-limit;;not a finite number" --divb-limit nan
expect_error sph-orszag-tang "--divb-limit: -1 is not in [0," --divb-limit -1
expect_error sph-sedov "--n: 25 is not allowed;;even" --n 25
expect_error sph-sedov "--plasma-beta 100;;--mhd" --plasma-beta 100
expect_error sph-sedov "--energy: 0 is not in (0, 1e10]" --energy 0
expect_error sph-sedov "--n 10000;;memory" --n 10000
expect_error sph-noh "--n: 5 is too small" --n 5
expect_error sph-noh "--resistivity-switch pm05;;--mhd" --resistivity-switch pm05
expect_error sph-gresho "--n: 8 is too small" --n 8
expect_error sph-field-loop "--n: 33 is not allowed;;even" --n 33
expect_error sph-field-decades "--n: 9 is not allowed;;--length 2.5" --length 2.5 --n 9
expect_error sph-field-decades "--decades" --decades 20
expect_error sph-pairing "--perturbation: 1 is not in [0, 1)" --perturbation 1
expect_error sph-pairing "--n: 4 is too small" --n 4
expect_error sph-mhd-blast "--plasma-beta: 0 is not in [1e-12, 1e12]" --plasma-beta 0
expect_error sph-mhd-blast "--n: 17 is not allowed;;even" --n 17
expect_error sph-shock-tube "--mach: 1 is not in (1, 10000]" --mach 1
expect_error sph-shock-tube "--plasma-beta 2;;--mhd" --plasma-beta 2
expect_error sph-shock-tube "--perturbation 0.1;;--dim 1" --perturbation 0.1
expect_error sph-shock-tube "--dim: 3 not in {1,2}" --dim 3
expect_error sph-dense-sphere "--contrast: 100 is not allowed;;perfect cube" --contrast 100
expect_ok sph-sedov --mhd --plasma-beta 1e10 --describe --out "$work/sedov-mhd"
expect_ok sph-noh --mhd --describe --out "$work/noh-mhd"

echo "test_bad_input: $cases cases, $failures failures"
[ $failures -eq 0 ]
