#!/usr/bin/env bash
# Authors the committed source grasps (datasets/grasps/) from the recipes (datasets/recipes/):
# each recipe on its source objects, replanned to force closure and checked by the judge.
# The evaluation manifest (datasets/eval.toml) transfers them. Rerun after changing a recipe,
# the hand or the replanner; tests/suite/source_grasps.rs checks the committed files still hold.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked --quiet
# author RECIPE OBJECT[:SEED]...: the recipe on each object, with the replanner's seed (default
# 0; a few objects need another start to find a grasp the judge accepts).
author() {
    local recipe=$1
    shift
    for spec in "$@"; do
        local object=${spec%%:*} seed=0
        [[ $spec == *:* ]] && seed=${spec##*:}
        ./target/release/warpgrasp author "datasets/recipes/$recipe.toml" \
            --object "datasets/default/$object.ply" --seed "$seed" \
            --out "datasets/grasps/${object}_${recipe##*_}.toml" \
            || echo "FAILED: $recipe on $object" >&2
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
author bottle_neck bottle_00
author hammer_handle hammer_00
author hammer_choked hammer_00
