#!/usr/bin/env bash
# Authors the committed source grasps (datasets/grasps/) from the recipes (datasets/recipes/):
# each recipe on its source objects, replanned to force closure and checked by the judge.
# The evaluation manifest (datasets/eval.toml) transfers them. Rerun after changing a recipe,
# the hand or the replanner; tests/suite/source_grasps.rs checks the committed files still hold.
set -euo pipefail
cd "$(dirname "$0")/.."
# Usage: bash scripts/author-grasps.sh [HAND [OUT]]: HAND is dlr_hit2 (the default: the recipes'
# own hand, grasps in datasets/grasps/), allegro or leap (grasps in datasets/grasps/HAND/; the
# recipes name roles, which each hand description maps to its links). OUT, a folder as deep in
# the repository as the default one (the grasp files name their hand relative to it), writes
# them elsewhere, so that a run that reads the committed grasps is not disturbed.
hand=${1:-dlr_hit2}
case $hand in
    dlr_hit2) hand_option=(); out=datasets/grasps ;;
    allegro) hand_option=(--hand datasets/hands/allegro/allegro_hand_right.toml) ;;
    leap) hand_option=(--hand datasets/hands/leap/leap_hand_right.toml) ;;
    *) echo "unknown hand $hand: give dlr_hit2, allegro or leap" >&2; exit 2 ;;
esac
out=${2:-${out:-datasets/grasps/$hand}}
mkdir -p "$out"
cargo build --release --locked --quiet
# RECIPE:OBJECT grasps that stay as committed, whatever `author` finds (README, Results).
# DLR/HIT: the neck grasp stays the fingertip pinch of the neck; the grasp that `author` now finds
# for the recipe holds, but by wrapping the whole bottle with the palm and the proximal links,
# and its transfers are judged (and fail) as that other grasp. drill_00's handle grasp holds as
# authored from the shared recipe; the holding grasps of the power recipes for drill_01's handle,
# the mug's handle and the spray bottle's support lost functional transfers on the development
# set, where those of drill_02's handle, the hammer's choked grasp and the shovel's upper grip
# did not ("Power recipes"). Allegro: the files authored before
# `author` required the hold; the holding grasps it finds for these recipes lost functional
# transfers on the development set, where the six others it finds did not ("Allegro source
# grasps that hold"). LEAP: the seven whose holding replacements lost functional transfers on the
# development set, where the four others did not ("LEAP source grasps that hold"), and three
# grasps authored before the requirement that hold all the same (drill_02's trigger, the mug's
# body, the shovel's upper grip), for which `author` now finds other holding grasps, not
# measured against them.
declare -A keep=()
case $hand in
    dlr_hit2) kept=(bottle_neck:bottle_00 drill_handle:drill_00 drill_handle:drill_01
        mug_handle:mug_00 spray_bottle_support:spray_bottle_00) ;;
    allegro) kept=(bottle_body:bottle_00 drill_handle:drill_00 drill_handle:drill_02
        hammer_choked:hammer_00 shovel_handle_lower:shovel_handle_00
        spray_bottle_trigger:spray_bottle_00 spray_bottle_support:spray_bottle_00) ;;
    leap) kept=(bottle_body:bottle_00 drill_trigger:drill_00 drill_handle:drill_01
        drill_handle:drill_02 mug_handle:mug_00 shovel_handle_side:shovel_handle_00
        spray_bottle_support:spray_bottle_00 drill_trigger:drill_02 mug_body:mug_00
        shovel_handle_upper:shovel_handle_00) ;;
esac
for spec in "${kept[@]}"; do keep[$spec]=1; done
# A hand's own recipes (datasets/recipes/HAND/) replace the shared ones of the same name: the
# DLR/HIT hand's power grasps, which name the palm and the proximal links (README, "Power
# recipes"). Two of them find their grasp only with a four times larger search.
declare -A wide=([dlr_hit2:shovel_handle_upper]=1 [dlr_hit2:hammer_choked]=1)
# author RECIPE OBJECT[:SEED]...: the recipe on each object, with the replanner's seed (default
# 0; a few objects need another start to find a grasp the judge accepts); where none is found,
# the next five seeds are tried.
author() {
    local recipe=$1
    shift
    local file=datasets/recipes/$recipe.toml search=()
    [[ -f datasets/recipes/$hand/$recipe.toml ]] && file=datasets/recipes/$hand/$recipe.toml
    [[ -n ${wide[$hand:$recipe]:-} ]] && search=(--starts 1024 --replans 24)
    for spec in "$@"; do
        local object=${spec%%:*} seed=0
        [[ $spec == *:* ]] && seed=${spec##*:}
        if [[ -n ${keep[$recipe:$object]:-} ]]; then
            echo "kept as committed: $recipe on $object" >&2
            continue
        fi
        local try done=false
        for try in $(seq "$seed" $((seed + 5))); do
            if ./target/release/warpgrasp author "$file" "${hand_option[@]}" "${search[@]}" \
                --object "datasets/default/$object.ply" --seed "$try" \
                --out "$out/${object}_${recipe##*_}.toml"; then
                done=true
                break
            fi
        done
        $done || echo "FAILED: $recipe on $object" >&2
    done
}
author spray_bottle_trigger spray_bottle_00
author spray_bottle_support spray_bottle_00
author joystick_button joystick_00 joystick_01
author shovel_handle_crossbar shovel_handle_00
author shovel_handle_upper shovel_handle_00
author shovel_handle_lower shovel_handle_00
author shovel_handle_side shovel_handle_00
author drill_trigger drill_00 drill_01 drill_02
author drill_handle drill_00:1 drill_01 drill_02
author mug_handle mug_00
author mug_body mug_00
author bottle_body bottle_00
# The committed grasps came from these seeds, chosen before `author` refused grasps that do not
# stay force closure when closed again from their files (as these seeds' first tries did).
# With the LEAP hand, seeds 0 and 1 gave such a grasp (epsilon 0.0003) or none; seed 2 gives
# epsilon 0.0155.
if [[ $hand == leap ]]; then author bottle_neck bottle_00:2; else author bottle_neck bottle_00; fi
# With the Allegro and LEAP hands, seed 0 gave such a grasp (epsilon 0.0001 and 0.0025); seed 1
# gives epsilon 0.0022 and 0.0019.
if [[ $hand == dlr_hit2 ]]; then author hammer_handle hammer_00; else author hammer_handle hammer_00:1; fi
author hammer_choked hammer_00
