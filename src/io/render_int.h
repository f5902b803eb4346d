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

/* the spread picture's legend (render_legend.c): a panel in the top-left
 * corner naming the end-point, contact and line colours, drawn into img */
void mgRender_spreadLegend(mgImage *img);
/* the legend font's pixel scale for a picture width_px wide */
int mgRender_legendScale(int width_px);

#endif
