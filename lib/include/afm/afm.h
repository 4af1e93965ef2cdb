/* afm — affordance maps for robots: the whole public C API.
 *
 * Start with common.h (errors, logging, conventions), then cloud.h (point
 * clouds in), scene.h (voxels, normals, floor, distance transform), body.h
 * (skeleton templates and poses) and features.h (pose features and the pose
 * iterator), labels.h (ground truth from marked regions), score.h (linear
 * scores of every pose), learn.h and model.h (training, models), map.h and
 * grid.h (affordance maps), plan.h (paths), search.h and search_eval.h
 * (object search), navsim.h (simulated walks among people), level.h
 * (levelling a tilted scan), synth.h (synthetic labelled rooms) and
 * render.h (pictures). edt.h is the distance transform on its own;
 * octomap.h is for programs that keep an OctoMap tree of their own.
 */
#ifndef AFM_AFM_H
#define AFM_AFM_H

#include "afm/common.h"
#include "afm/cloud.h"
#include "afm/octomap.h"
#include "afm/edt.h"
#include "afm/scene.h"
#include "afm/body.h"
#include "afm/features.h"
#include "afm/labels.h"
#include "afm/model.h"
#include "afm/learn.h"
#include "afm/render.h"
#include "afm/score.h"
#include "afm/synth.h"
#include "afm/plan.h"
#include "afm/search.h"
#include "afm/level.h"
#include "afm/grid.h"
#include "afm/map.h"
#include "afm/navsim.h"
#include "afm/search_eval.h"

#endif /* AFM_AFM_H */
