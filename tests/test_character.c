/* Characters (character.h): a character is exactly its parts run in order
 * (compared with a mixer + play list + instance built by hand), its IK puts a
 * foot on the target (distance measured on the model matrices), crowds split
 * into ranges give bit-identical results, frames allocate nothing, and every
 * allocation failure of creation is reported without a leak. */
#include <math.h>
#include <string.h>

#include "animix/animix.h"
#include "harness.h"

/* Hips -> {LeftUpLeg -> LeftLeg -> LeftFoot, RightUpLeg -> RightLeg -> RightFoot}. */
enum { HIPS, LUP, LLEG, LFOOT, RUP, RLEG, RFOOT, BONES };
static const char *const names[BONES] = {"Hips", "LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg", "RightLeg",
                                         "RightFoot"};

typedef struct scene {
    amx_skeleton *skeleton;
    amx_animation_set *set;
    uint32_t walk, run;
} scene;

static amx_quat about_x(double deg)
{
    double h = deg * 3.14159265358979323846 / 360.0;
    return amx_quat_make((float)sin(h), 0.0f, 0.0f, (float)cos(h));
}

/* A clip swinging both legs by +-swing degrees over `length` seconds (3 keys). */
static amx_animation *swing(const char *name, double swing_deg, float length, const amx_allocator *a)
{
    static const int legs[4] = {LUP, RUP, LLEG, RLEG};
    float times[3] = {0.0f, length * 0.5f, length};
    amx_track *tracks[4];
    char track_names[4][32];
    const char *track_ptrs[4];
    for (int k = 0; k < 4; k++) {
        double sign = k % 2 ? -1.0 : 1.0, knee = k >= 2 ? 0.5 : 1.0;
        amx_quat keys[3] = {about_x(sign * knee * swing_deg), about_x(-sign * knee * swing_deg),
                            about_x(sign * knee * swing_deg)};
        amx_track_desc d;
        memset(&d, 0, sizeof d);
        d.kind = AMX_TRACK_KIND_LINEAR;
        d.type = AMX_TYPE_QUAT;
        d.key_count = 3;
        d.times = times;
        d.values.q = keys;
        CHECK_RESULT(amx_track_create(&d, a, &tracks[k], NULL), AMX_OK);
        snprintf(track_names[k], sizeof track_names[k], "%s.rotquat", names[legs[k]]);
        track_ptrs[k] = track_names[k];
    }
    amx_animation_desc d;
    memset(&d, 0, sizeof d);
    d.name = name;
    d.track_names = track_ptrs;
    d.tracks = tracks;
    d.track_count = 4;
    amx_animation *anim = NULL;
    CHECK_RESULT(amx_animation_create(&d, a, &anim, NULL), AMX_OK);
    return anim;
}

static void scene_init(scene *s, const amx_allocator *a)
{
    static const int32_t parents[BONES] = {-1, HIPS, LUP, LLEG, HIPS, RUP, RLEG};
    static const float pos[BONES][3] = {{0, 1, 0},     {0.1f, 0, 0},  {0, -0.45f, 0}, {0, -0.45f, 0},
                                        {-0.1f, 0, 0}, {0, -0.45f, 0}, {0, -0.45f, 0}};
    amx_bone_desc b[BONES];
    memset(b, 0, sizeof b);
    for (int i = 0; i < BONES; i++) {
        b[i].name = names[i];
        b[i].parent = parents[i];
        b[i].pos = amx_vec3_make(pos[i][0], pos[i][1], pos[i][2]);
    }
    memset(s, 0, sizeof *s);
    CHECK_RESULT(amx_skeleton_create(b, BONES, a, &s->skeleton, NULL), AMX_OK);
    amx_animation *anims[2] = {swing("walk", 20.0, 1.0f, a), swing("run", 40.0, 0.7f, a)};
    amx_animation_set_desc sd = {anims, 2, NULL, 0};
    CHECK_RESULT(amx_animation_set_create(&sd, a, &s->set, NULL), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(s->set, "walk", &s->walk), AMX_OK);
    CHECK_RESULT(amx_animation_set_find_animation(s->set, "run", &s->run), AMX_OK);
}

static void scene_free(scene *s)
{
    amx_animation_set_free(s->set);
    amx_skeleton_free(s->skeleton);
}

static amx_character_desc desc_of(const scene *s)
{
    amx_character_desc d;
    memset(&d, 0, sizeof d);
    d.set = s->set;
    d.skeleton = s->skeleton;
    return d;
}

/* walk from 0, a transition to run at 1 s over 0.5 s, both in sync group 0. */
static void set_mix(amx_playlist *pl, const scene *s)
{
    uint32_t slot = 0;
    CHECK_RESULT(amx_playlist_transition(pl, s->walk, 0.0, 0.0f, AMX_WRAP_MODE_REPEAT, &slot), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(pl, slot, 0), AMX_OK);
}

static void start_run(amx_playlist *pl, const scene *s)
{
    uint32_t slot = 0;
    CHECK_RESULT(amx_playlist_transition(pl, s->run, 1.0, 0.5f, AMX_WRAP_MODE_REPEAT, &slot), AMX_OK);
    CHECK_RESULT(amx_playlist_set_sync_group(pl, slot, 0), AMX_OK);
}

TEST(create_errors)
{
    scene s;
    scene_init(&s, NULL);
    amx_character *c = (amx_character *)(uintptr_t)1;
    amx_error err;
    amx_character_desc d = desc_of(&s);
    CHECK_RESULT(amx_character_create(NULL, NULL, &c, &err), AMX_ERR_INVALID_ARGUMENT);
    d.set = NULL;
    CHECK_RESULT(amx_character_create(&d, NULL, &c, &err), AMX_ERR_INVALID_ARGUMENT);
    d = desc_of(&s);
    d.skeleton = NULL;
    CHECK_RESULT(amx_character_create(&d, NULL, &c, &err), AMX_ERR_INVALID_ARGUMENT);
    d = desc_of(&s);
    d.quat_blend = AMX_QUAT_BLEND_COUNT;
    CHECK_RESULT(amx_character_create(&d, NULL, &c, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "mixer") != NULL);
    d = desc_of(&s);
    d.skip = 8u;
    CHECK_RESULT(amx_character_create(&d, NULL, &c, &err), AMX_ERR_INVALID_ARGUMENT);
    CHECK(strstr(err.message, "skeleton instance") != NULL);
    d = desc_of(&s);
    d.lod_blend_distance = NAN;
    CHECK_RESULT(amx_character_create(&d, NULL, &c, &err), AMX_ERR_NON_FINITE);
    CHECK(c == (amx_character *)(uintptr_t)1); /* untouched on failure */
    amx_character_free(NULL);
    CHECK(amx_character_playlist(NULL) == NULL && amx_character_mixer(NULL) == NULL);
    CHECK_RESULT(amx_character_advance(NULL, 0.0, NULL), AMX_ERR_INVALID_ARGUMENT);
    d = desc_of(&s);
    CHECK_RESULT(amx_character_create(&d, NULL, &c, &err), AMX_OK);
    CHECK_RESULT(amx_character_advance(c, (double)NAN, NULL), AMX_ERR_NON_FINITE);
    CHECK_EQ_INT(amx_character_bone_count(c), BONES);
    amx_character_free(c);
    scene_free(&s);
}

/* The character's frame is its parts run in order: bit-identical matrices. */
TEST(equals_its_parts)
{
    scene s;
    scene_init(&s, NULL);
    amx_character_desc d = desc_of(&s);
    amx_character *c = NULL;
    CHECK_RESULT(amx_character_create(&d, NULL, &c, NULL), AMX_OK);
    amx_mixer_desc md = {s.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    amx_mixer *mixer = NULL;
    amx_skeleton_instance *inst = NULL;
    amx_playlist pl;
    CHECK_RESULT(amx_mixer_create(&md, NULL, &mixer), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(s.skeleton, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, mixer, NULL), AMX_OK);
    amx_playlist_init(&pl, s.set);
    set_mix(&pl, &s);
    set_mix(amx_character_playlist(c), &s);
    amx_mat34 root = amx_mat34_translation(amx_vec3_make(0.0f, 0.0f, 2.0f));
    uint32_t same = 0, frames = 0;
    float swing_max = 0.0f;
    for (int f = 0; f < 180; f++, frames++) {
        double t = f / 60.0;
        if (f == 60) {
            start_run(&pl, &s);
            start_run(amx_character_playlist(c), &s);
        }
        CHECK_RESULT(amx_playlist_setup_mixer(&pl, mixer, t), AMX_OK);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        amx_skeleton_instance_compute(inst, &root);
        CHECK_RESULT(amx_character_advance(c, t, &root), AMX_OK);
        same += memcmp(amx_skeleton_instance_model_matrices(inst), amx_character_model_matrices(c),
                       BONES * sizeof(amx_mat34)) == 0 &&
                memcmp(amx_skeleton_instance_world_matrices(inst), amx_character_world_matrices(c),
                       BONES * sizeof(amx_mat34)) == 0 &&
                memcmp(amx_skeleton_instance_skin_matrices(inst), amx_character_skin_matrices(c),
                       BONES * sizeof(amx_mat34)) == 0;
        amx_quat q = amx_transform_rot_quat(amx_skeleton_instance_bone(amx_character_instance(c), LUP));
        swing_max = fabsf(q.x) > swing_max ? fabsf(q.x) : swing_max;
    }
    CHECK_EQ_INT(same, frames);
    /* The mix really moved the legs: run swings 40 degrees (|x| = sin 20 deg = 0.342). */
    CHECK_MSG(fabsf(swing_max - 0.342f) < 0.01f, "largest swing %g", (double)swing_max);
    amx_skeleton_instance_free(inst);
    amx_mixer_free(mixer);
    amx_character_free(c);
    scene_free(&s);
}

static double distance_to(const amx_mat34 *m, amx_vec3 p)
{
    double dx = (double)m->m[9] - (double)p.x, dy = (double)m->m[10] - (double)p.y, dz = (double)m->m[11] - (double)p.z;
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Two-bone IK on the left leg: the foot's joint (its model matrix's origin)
 * lands on a reachable target every frame; the right leg is the mix alone. */
TEST(ik_puts_the_foot_on_the_target)
{
    scene s;
    scene_init(&s, NULL);
    amx_character_desc d = desc_of(&s);
    amx_character *c = NULL, *plain = NULL;
    CHECK_RESULT(amx_character_create(&d, NULL, &c, NULL), AMX_OK);
    CHECK_RESULT(amx_character_create(&d, NULL, &plain, NULL), AMX_OK);
    set_mix(amx_character_playlist(c), &s);
    set_mix(amx_character_playlist(plain), &s);
    amx_ik_two_bone_job job;
    memset(&job, 0, sizeof job);
    job.start_bone = LUP, job.mid_bone = LLEG, job.end_bone = LFOOT;
    job.pole = amx_vec3_make(0.0f, 0.0f, 1.0f);
    job.weight = 1.0f;
    uint32_t index = 99;
    CHECK_RESULT(amx_character_add_two_bone_ik(c, &job, &index), AMX_OK);
    CHECK_EQ_INT(index, 0);
    CHECK(amx_character_aim_ik(c, 0) == NULL && amx_character_two_bone_ik(c, 1) == NULL);
    double worst = 0.0;
    uint32_t right_same = 0;
    for (int f = 0; f < 120; f++) {
        double t = f / 60.0;
        /* A step 0.2 m up, moving forward and back: within the leg's 0.9 m reach from the hip at (0.1, 1, 0). */
        amx_vec3 target = amx_vec3_make(0.1f, 0.3f, 0.2f * (float)sin(t * 3.0));
        amx_character_two_bone_ik(c, index)->target = target;
        CHECK_RESULT(amx_character_advance(c, t, NULL), AMX_OK);
        CHECK_RESULT(amx_character_advance(plain, t, NULL), AMX_OK);
        CHECK(amx_character_two_bone_ik(c, index)->reached);
        double e = distance_to(&amx_character_model_matrices(c)[LFOOT], target);
        worst = e > worst ? e : worst;
        right_same += memcmp(&amx_character_model_matrices(c)[RUP], &amx_character_model_matrices(plain)[RUP],
                             3 * sizeof(amx_mat34)) == 0;
    }
    CHECK_MSG(worst < 1e-5, "foot %g from its target", worst);
    CHECK_EQ_INT(right_same, 120);
    amx_character_clear_ik(c);
    CHECK(amx_character_two_bone_ik(c, 0) == NULL);
    for (uint32_t i = 0; i < AMX_CHARACTER_MAX_IK; i++)
        CHECK_RESULT(amx_character_add_two_bone_ik(c, &job, NULL), AMX_OK);
    CHECK_RESULT(amx_character_add_two_bone_ik(c, &job, NULL), AMX_ERR_LIMIT);
    job.mid_bone = RLEG; /* not below LeftUpLeg: the job's own validation */
    amx_character_clear_ik(c);
    CHECK_RESULT(amx_character_add_two_bone_ik(c, &job, NULL), AMX_ERR_PARENT_ORDER);
    amx_character_free(plain);
    amx_character_free(c);
    scene_free(&s);
}

/* A crowd advanced as two ranges equals one range and one by one. */
TEST(crowd_ranges_are_bit_identical)
{
    enum { COUNT = 7 };
    scene s;
    scene_init(&s, NULL);
    amx_character_desc d = desc_of(&s);
    amx_character *a[COUNT], *b[COUNT];
    for (int i = 0; i < COUNT; i++) {
        CHECK_RESULT(amx_character_create(&d, NULL, &a[i], NULL), AMX_OK);
        CHECK_RESULT(amx_character_create(&d, NULL, &b[i], NULL), AMX_OK);
        for (int k = 0; k < 2; k++) {
            amx_playlist *pl = amx_character_playlist(k ? b[i] : a[i]);
            CHECK_RESULT(amx_playlist_set_animation(pl, 0, (int32_t)s.walk), AMX_OK);
            CHECK_RESULT(amx_playlist_set_animation(pl, 1, (int32_t)s.run), AMX_OK);
            CHECK_RESULT(amx_playlist_set_weight(pl, 1, 0.1f * (float)i), AMX_OK);
            CHECK_RESULT(amx_playlist_set_time_origin(pl, 0, -0.05 * i), AMX_OK);
        }
    }
    uint32_t same = 0;
    for (int f = 0; f < 30; f++) {
        double t = f / 30.0;
        uint32_t begin, end;
        amx_pose_range_split(COUNT, 2, 0, &begin, &end);
        CHECK_RESULT(amx_character_advance_range(a, begin, end, t, NULL), AMX_OK);
        amx_pose_range_split(COUNT, 2, 1, &begin, &end);
        CHECK_RESULT(amx_character_advance_range(a, begin, end, t, NULL), AMX_OK);
        for (int i = 0; i < COUNT; i++)
            CHECK_RESULT(amx_character_advance(b[i], t, NULL), AMX_OK);
        for (int i = 0; i < COUNT; i++)
            same += memcmp(amx_character_skin_matrices(a[i]), amx_character_skin_matrices(b[i]),
                           BONES * sizeof(amx_mat34)) == 0;
    }
    CHECK_EQ_INT(same, 30 * COUNT);
    CHECK_RESULT(amx_character_advance_range(NULL, 0, 1, 0.0, NULL), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_character_advance_range(NULL, 0, 0, 0.0, NULL), AMX_OK);
    for (int i = 0; i < COUNT; i++)
        amx_character_free(a[i]), amx_character_free(b[i]);
    scene_free(&s);
}

TEST(frames_do_not_allocate)
{
    amx_test_allocator al;
    amx_test_allocator_init(&al, 0);
    scene s;
    scene_init(&s, &al.allocator);
    amx_character_desc d = desc_of(&s);
    amx_character *c = NULL;
    CHECK_RESULT(amx_character_create(&d, &al.allocator, &c, NULL), AMX_OK);
    set_mix(amx_character_playlist(c), &s);
    start_run(amx_character_playlist(c), &s);
    amx_ik_two_bone_job job;
    memset(&job, 0, sizeof job);
    job.start_bone = RUP, job.mid_bone = RLEG, job.end_bone = RFOOT, job.weight = 0.5f;
    job.target = amx_vec3_make(-0.1f, 0.2f, 0.1f);
    CHECK_RESULT(amx_character_add_two_bone_ik(c, &job, NULL), AMX_OK);
    CHECK_RESULT(amx_character_advance(c, 0.0, NULL), AMX_OK);  /* walk's clip */
    CHECK_RESULT(amx_character_advance(c, 1.01, NULL), AMX_OK); /* run's clip, made when run starts */
    long attempts = al.attempts;
    for (int f = 0; f < 300; f++)
        CHECK_RESULT(amx_character_advance(c, 1.01 + f / 60.0, NULL), AMX_OK);
    CHECK_EQ_INT(al.attempts, attempts);
    amx_character_free(c);
    scene_free(&s);
    CHECK_EQ_INT(al.live_blocks, 0);
}

/* Every allocation of creation may fail: an error, nothing leaked, then success. */
TEST(creation_faults)
{
    scene s;
    scene_init(&s, NULL);
    amx_character_desc d = desc_of(&s);
    long failures = 0;
    for (long fail_at = 1; fail_at < 200; fail_at++) {
        amx_test_allocator al;
        amx_test_allocator_init(&al, fail_at);
        amx_character *c = NULL;
        amx_result r = amx_character_create(&d, &al.allocator, &c, NULL);
        if (r == AMX_OK) {
            CHECK_RESULT(amx_playlist_set_animation(amx_character_playlist(c), 0, (int32_t)s.walk), AMX_OK);
            amx_result fr = amx_character_advance(c, 0.5, NULL); /* the clip: may fail too */
            CHECK(fr == AMX_OK || fr == AMX_ERR_OUT_OF_MEMORY);
            amx_character_free(c);
            CHECK_EQ_INT(al.live_blocks, 0);
            if (fr == AMX_OK && al.attempts < fail_at)
                break;
            continue;
        }
        failures++;
        CHECK_RESULT(r, AMX_ERR_OUT_OF_MEMORY);
        CHECK(c == NULL);
        CHECK_EQ_INT(al.live_blocks, 0);
    }
    CHECK(failures >= 3);
    scene_free(&s);
}

/* ---- compressed clips in a mixer slot and in a pose character ---- */

static bool same_pose(const amx_pose *a, const amx_pose *b)
{
    size_t n = a->bone_count;
    return memcmp(a->translations, b->translations, n * sizeof *a->translations) == 0 &&
           memcmp(a->rotations, b->rotations, n * sizeof *a->rotations) == 0 &&
           memcmp(a->scales, b->scales, n * sizeof *a->scales) == 0;
}

/* The rotations of the animated bones (the legs: the only channels the
 * clips animate, so the only ones the mixer writes) agree bit for bit. */
static bool same_leg_rotations(const amx_pose *a, const amx_pose *b)
{
    static const int legs[4] = {LUP, LLEG, RUP, RLEG};
    for (int k = 0; k < 4; k++)
        if (memcmp(&a->rotations[legs[k]], &b->rotations[legs[k]], sizeof(amx_quat)) != 0)
            return false;
    return true;
}

/* The instance's bone values as a pose (read through amx_skeleton_instance_bone). */
static void instance_pose(amx_skeleton_instance *inst, amx_pose *out)
{
    for (uint32_t b = 0; b < out->bone_count; b++) {
        const amx_value *v = amx_skeleton_instance_bone(inst, b)->values;
        out->translations[b] = v[AMX_TRANSFORM_POS].as.v3;
        out->rotations[b] = v[AMX_TRANSFORM_ROTQUAT].as.q;
        out->scales[b] = v[AMX_TRANSFORM_SCALE].as.v3;
    }
}

/* A lone compressed slot plays exactly amx_compressed_clip_sample's pose; with
 * a second (track) slot, exactly amx_pose_blend of the two samples; an additive
 * slot and NULL go back to the tracks. */
TEST(compressed_clips_in_a_mixer_slot)
{
    scene s;
    scene_init(&s, NULL);
    const amx_animation *walk = amx_animation_set_animation(s.set, s.walk);
    amx_compressed_clip *cwalk = NULL;
    amx_error err;
    CHECK_RESULT(amx_compressed_clip_create(s.skeleton, walk, NULL, NULL, NULL, &cwalk, NULL, &err), AMX_OK);
    amx_mixer_desc md = {s.set, AMX_QUAT_BLEND_WEIGHTED_SUM, 0u};
    amx_mixer *mixer = NULL;
    amx_skeleton_instance *inst = NULL;
    CHECK_RESULT(amx_mixer_create(&md, NULL, &mixer), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_create(s.skeleton, NULL, NULL, &inst), AMX_OK);
    CHECK_RESULT(amx_skeleton_instance_register(inst, mixer, NULL), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 0, s.walk), AMX_OK);
    CHECK_RESULT(amx_mixer_set_compressed_clip(mixer, s.walk, cwalk), AMX_OK); /* after the slot: its context now */
    CHECK_RESULT(amx_mixer_set_compressed_clip(mixer, 2, cwalk), AMX_ERR_INDEX_RANGE);
    amx_pose *want = NULL, *got = NULL, *run_pose = NULL, *blend = NULL, *rest = NULL;
    CHECK_RESULT(amx_pose_create(BONES, s.skeleton, NULL, &want), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s.skeleton, NULL, &got), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s.skeleton, NULL, &run_pose), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s.skeleton, NULL, &blend), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s.skeleton, NULL, &rest), AMX_OK);
    amx_pose_clip *run_clip = NULL;
    CHECK_RESULT(amx_pose_clip_create(s.skeleton, amx_animation_set_animation(s.set, s.run), NULL, NULL, &run_clip,
                                      NULL),
                 AMX_OK);
    uint32_t lone = 0, blended = 0;
    for (int k = 0; k < 50; k++) {
        float t = (float)k * 0.0213f;
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 0, t), AMX_OK);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        amx_compressed_clip_sample(cwalk, t, NULL, want);
        instance_pose(inst, got);
        lone += same_pose(got, want);
    }
    CHECK_EQ_INT(lone, 50);
    CHECK_RESULT(amx_mixer_set_slot_animation(mixer, 1, s.run), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(mixer, 0, 0.6f), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_weight(mixer, 1, 0.4f), AMX_OK);
    for (int k = 0; k < 50; k++) {
        float t = (float)k * 0.0137f;
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 0, t), AMX_OK);
        CHECK_RESULT(amx_mixer_set_slot_time(mixer, 1, t * 0.7f), AMX_OK);
        amx_mixer_eval(mixer, AMX_EVAL_ALL);
        amx_compressed_clip_sample(cwalk, t, NULL, want);
        amx_pose_sample(run_clip, t * 0.7f, NULL, run_pose);
        amx_pose_layer layers[2] = {{want, 0.6f, NULL}, {run_pose, 0.4f, NULL}};
        amx_pose_blend(layers, 2, rest, blend);
        instance_pose(inst, got);
        blended += same_leg_rotations(got, blend);
    }
    CHECK_EQ_INT(blended, 50);
    /* Back to the tracks: a lone walk equals its pose clip's sample. */
    CHECK_RESULT(amx_mixer_set_compressed_clip(mixer, s.walk, NULL), AMX_OK);
    CHECK_RESULT(amx_mixer_empty_slot(mixer, 1), AMX_OK);
    amx_pose_clip *walk_clip = NULL;
    CHECK_RESULT(amx_pose_clip_create(s.skeleton, walk, NULL, NULL, &walk_clip, NULL), AMX_OK);
    CHECK_RESULT(amx_mixer_set_slot_time(mixer, 0, 0.3f), AMX_OK);
    amx_mixer_eval(mixer, AMX_EVAL_ALL);
    amx_pose_sample(walk_clip, 0.3f, NULL, want);
    instance_pose(inst, got);
    CHECK(same_pose(got, want));
    amx_pose_clip_free(walk_clip);
    amx_pose_clip_free(run_clip);
    amx_pose_free(want), amx_pose_free(got), amx_pose_free(run_pose), amx_pose_free(blend), amx_pose_free(rest);
    amx_skeleton_instance_free(inst);
    amx_mixer_free(mixer);
    CHECK_RESULT(amx_mixer_set_compressed_clip(NULL, 0, cwalk), AMX_ERR_INVALID_ARGUMENT);
    amx_compressed_clip_free(cwalk);
    scene_free(&s);
}

TEST(compressed_clips_in_a_pose_character)
{
    scene s;
    scene_init(&s, NULL);
    const amx_animation *walk = amx_animation_set_animation(s.set, s.walk);
    amx_compressed_clip *cwalk = NULL;
    amx_compressed_context *ctx = NULL;
    CHECK_RESULT(amx_compressed_clip_create(s.skeleton, walk, NULL, NULL, NULL, &cwalk, NULL, NULL), AMX_OK);
    CHECK_RESULT(amx_compressed_context_create(cwalk, NULL, &ctx), AMX_OK);
    amx_pose_clip *clip = NULL;
    CHECK_RESULT(amx_pose_clip_create(s.skeleton, walk, NULL, NULL, &clip, NULL), AMX_OK);
    const amx_pose_clip *clips[1] = {clip};
    amx_pose_character_desc d = {s.skeleton, 1, clips};
    amx_pose_character *c = NULL;
    amx_pose_workspace *w = NULL;
    CHECK_RESULT(amx_pose_character_create(&d, NULL, &c), AMX_OK);
    CHECK_RESULT(amx_pose_workspace_create(BONES, NULL, &w), AMX_OK);
    CHECK_RESULT(amx_pose_character_set_layer_compressed(c, 1, cwalk, ctx), AMX_ERR_INVALID_ARGUMENT);
    CHECK_RESULT(amx_pose_character_set_layer_compressed(c, 0, cwalk, ctx), AMX_OK);
    amx_pose *sample = NULL, *rest = NULL, *want = NULL;
    CHECK_RESULT(amx_pose_create(BONES, s.skeleton, NULL, &sample), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s.skeleton, NULL, &rest), AMX_OK);
    CHECK_RESULT(amx_pose_create(BONES, s.skeleton, NULL, &want), AMX_OK);
    uint32_t same = 0;
    for (int k = 0; k < 40; k++) {
        float t = (float)k * 0.025f;
        CHECK_RESULT(amx_pose_character_set_layer(c, 0, t, 1.0f, NULL), AMX_OK);
        amx_pose_character_evaluate(c, w);
        amx_compressed_clip_sample(cwalk, t, NULL, sample); /* the character blends its one layer */
        amx_pose_layer layer = {sample, 1.0f, NULL};
        amx_pose_blend(&layer, 1, rest, want);
        same += same_pose(amx_pose_workspace_pose(w), want);
    }
    amx_pose_free(sample), amx_pose_free(rest);
    CHECK_EQ_INT(same, 40);
    amx_pose_free(want);
    amx_pose_workspace_free(w);
    amx_pose_character_free(c);
    amx_pose_clip_free(clip);
    amx_compressed_context_free(ctx);
    amx_compressed_clip_free(cwalk);
    scene_free(&s);
}

TEST_MAIN(TEST_ENTRY(create_errors), TEST_ENTRY(equals_its_parts), TEST_ENTRY(ik_puts_the_foot_on_the_target),
          TEST_ENTRY(crowd_ranges_are_bit_identical), TEST_ENTRY(frames_do_not_allocate),
          TEST_ENTRY(creation_faults), TEST_ENTRY(compressed_clips_in_a_mixer_slot),
          TEST_ENTRY(compressed_clips_in_a_pose_character))
