/* The IK panel of the demo: a step in front of the character, the left foot
 * put on it by amx_ik_two_bone_run. */
#include <math.h>
#include <string.h>

#include "cli.h"
#include "demo.h"

static const cli_color ik_color = {230, 140, 0};

/* A foot with a parent and a grandparent: the left one when the names tell
 * the sides ("LeftFoot", "foot.L", "Bip01 L Foot"), else any. -1 if none. */
static int32_t find_foot(const amx_skeleton *skel)
{
    static const char *const words[] = {"foot", "ankle"};
    int32_t any = -1;
    for (uint32_t b = 0; b < amx_skeleton_bone_count(skel); b++) {
        const char *name = amx_skeleton_bone_name(skel, b);
        int32_t parent = amx_skeleton_bone_parent(skel, b);
        if (parent < 0 || amx_skeleton_bone_parent(skel, (uint32_t)parent) < 0)
            continue;
        for (size_t w = 0; w < sizeof words / sizeof words[0]; w++) {
            if (!cli_name_contains(name, words[w]))
                continue;
            if (cli_bone_side(name) > 0)
                return (int32_t)b;
            if (any < 0)
                any = (int32_t)b;
        }
    }
    return any;
}

static amx_vec3 joint(const amx_mat34 *model, uint32_t bone)
{
    return amx_vec3_make(model[bone].m[9], model[bone].m[10], model[bone].m[11]);
}

/* Model-space up and forward axes: the view shows model Y up and +Z ahead
 * (Z-up files: Z up, -Y ahead; see cli_up_point). */
static void model_axes(cli_up_axis up, amx_vec3 *up_axis, amx_vec3 *forward)
{
    *up_axis = up == CLI_UP_Z ? amx_vec3_make(0.0f, 0.0f, 1.0f) : amx_vec3_make(0.0f, 1.0f, 0.0f);
    *forward = up == CLI_UP_Z ? amx_vec3_make(0.0f, -1.0f, 0.0f) : amx_vec3_make(0.0f, 0.0f, 1.0f);
}

/* The target: the foot's joint at t = 0 raised by a quarter of the leg's
 * length and moved a tenth ahead; the step's top is the target minus the
 * foot joint's height above the lowest joint. The target follows the hips
 * (the start bone's parent) horizontally, for animations that travel. */
static void place_step(demo_scene *s, const cli_rig *rig)
{
    const amx_mat34 *model = amx_skeleton_instance_model_matrices(rig->instance);
    uint32_t foot = s->step.foot, mid = (uint32_t)amx_skeleton_bone_parent(s->skel, foot);
    uint32_t start = (uint32_t)amx_skeleton_bone_parent(s->skel, mid);
    int32_t hips = amx_skeleton_bone_parent(s->skel, start);
    amx_vec3 f = joint(model, foot), up, ahead;
    float leg = amx_vec3_length(amx_vec3_sub(joint(model, mid), joint(model, start))) +
                amx_vec3_length(amx_vec3_sub(f, joint(model, mid)));
    model_axes(s->up, &up, &ahead);
    s->step.target = amx_vec3_add(f, amx_vec3_add(amx_vec3_scale(up, 0.25f * leg), amx_vec3_scale(ahead, 0.1f * leg)));
    s->step.follow = hips >= 0 ? (uint32_t)hips : start;
    s->step.follow_origin = joint(model, s->step.follow);
    float lowest = INFINITY;
    for (uint32_t b = 0; b < s->bone_count; b++)
        if (s->drawn[b])
            lowest = fminf(lowest, cli_up_point(joint(model, b), s->up).y);
    float ankle = cli_up_point(f, s->up).y - lowest;
    s->step.drop = ankle > 0.0f ? ankle : 0.0f;
    s->step.back = 0.25f * leg;
    s->step.front = 0.35f * leg;
}

void demo_ik_spec(const demo_scene *s, double fade_from, cli_ik *out)
{
    amx_vec3 up, ahead;
    model_axes(s->up, &up, &ahead);
    memset(out, 0, sizeof *out);
    out->end_bone = amx_skeleton_bone_name(s->skel, s->step.foot);
    out->target = s->step.target;
    out->weight = 1.0f;
    out->fade_from = fade_from;
    out->fade_to = s->step.fade_end;
    out->follow_bone = (int32_t)s->step.follow;
    out->follow_origin = s->step.follow_origin;
    out->follow_axes = amx_vec3_sub(amx_vec3_make(1.0f, 1.0f, 1.0f), amx_vec3_mul(up, up)); /* horizontal */
}

int demo_prepare_step(demo_scene *s)
{
    memset(&s->step, 0, sizeof s->step);
    int32_t foot = find_foot(s->skel);
    if (foot < 0)
        return CLI_EXIT_OK; /* the panel then says so and shows A alone */
    s->step.found = true;
    s->step.foot = (uint32_t)foot;
    cli_rig *rig = NULL;
    cli_mix mix;
    memset(&mix, 0, sizeof mix);
    mix.slot_count = 1;
    mix.slots[0] = cli_slot_of(s->a, 1.0f, 0.0);
    amx_result r = cli_rig_create(s->asset, s->skel, &rig);
    if (r == AMX_OK)
        r = cli_rig_set_mix(rig, &mix);
    if (r == AMX_OK)
        r = cli_rig_eval(rig, 0.0);
    if (r == AMX_OK)
        place_step(s, rig);
    cli_rig_free(rig);
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(s->source, "demo", r, NULL);
}

void demo_color_ik_leg(const demo_scene *s, const cli_rig *rig, double ik_weight, cli_color *colors)
{
    if (rig->ik_count == 0 || !(ik_weight > 0.0))
        return;
    const amx_ik_two_bone_job *job = rig->ik[0];
    for (uint32_t b = 0; b < s->bone_count; b++)
        if (b == job->mid_bone || b == job->end_bone)
            colors[b] = cli_color_mix(colors[b], ik_color, (float)ik_weight);
}

void demo_check_ik(const demo_scene *s, demo_panel *p, const cli_rig *rig)
{
    if (rig->ik_count == 0 || rig->ik[0]->weight < 1.0f)
        return;
    const amx_mat34 *model = amx_skeleton_instance_model_matrices(rig->instance);
    double d = (double)amx_vec3_length(amx_vec3_sub(joint(model, s->step.foot), rig->ik[0]->target));
    p->ik_max_distance = fmax(p->ik_max_distance, d);
    p->ik_full++;
    p->ik_reached += rig->ik[0]->reached;
}
