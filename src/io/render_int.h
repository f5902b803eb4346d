/* Internals shared by the render module's files (render.c, render_camera.c). */
#ifndef MICROGA_RENDER_INT_H
#define MICROGA_RENDER_INT_H

#include "microga/render.h"

/* where the robot is drawn: the log's final pose, or the start without a log */
void mgRender_robotPose(const mgWorld *world, const mgLog *log, double pos[3], double *yaw_rad);
/* world-frame axis-aligned bounds (m) of a box, cylinder or sphere */
void mgRender_geomBounds(const mgGeom *g, double lo[3], double hi[3]);

/* mgRender_camera fitted to the samples' trajectories and end points too */
void mgRender_cameraSpread(const mgWorld *world, const mgLog *log, const mgLog *samples, int n,
                           const mgRenderDef *def, mgCamera *cam);

#endif
