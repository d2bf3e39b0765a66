/* animix/animix.h - the whole public API of animix.
 *
 * animix is a C11 runtime for keyframed animation: typed values that blend
 * (value.h), objects that expose them (animatable.h, transform.h), keyframe
 * tracks (track.h), animations and animation sets (animation.h,
 * animation_set.h), skeleton weight templates (weight_template.h) and the
 * channel mixer that layers up to 8 animations (mixer.h). Maths in math.h,
 * errors in result.h, allocators in alloc.h, version in version.h, file
 * contents in asset.h, skeletons in skeleton.h, play lists in playlist.h,
 * inverse kinematics in ik.h, retargeting in retarget.h, root motion in
 * root_motion.h, events and markers in markers.h, the fast skeleton pose
 * path in pose.h (characters and the crowd hook in pose_character.h).
 * The binary .amx format is in amx_format.h; the importers (gltf.h, bvh.h,
 * assimp.h) and the JSON format (json_format.h) are in the animix_io library. */
#ifndef AMX_ANIMIX_H
#define AMX_ANIMIX_H

#include "api.h"
#include "alloc.h"
#include "animatable.h"
#include "animation.h"
#include "animation_set.h"
#include "amx_format.h"
#include "asset.h"
#include "formats.h"
#include "math.h"
#include "mixer.h"
#include "result.h"
#include "track.h"
#include "transform.h"
#include "value.h"
#include "version.h"
#include "weight_template.h"
#include "skeleton.h"
#include "playlist.h"
#include "ik.h"
#include "retarget.h"
#include "root_motion.h"
#include "markers.h"
#include "pose.h"
#include "pose_character.h"
#include "additive.h"
#include "compress.h"
#include "character.h"

#endif /* AMX_ANIMIX_H */
