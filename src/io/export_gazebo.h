/* Internal: `microga export --format gazebo` (export_gazebo.c). */
#ifndef MICROGA_EXPORT_GAZEBO_H
#define MICROGA_EXPORT_GAZEBO_H

#include <stdio.h>

#include "microga/statelog.h"
#include "microga/world.h"

/* writes a copy of world's file in which the robot's <include> or <model>
 * is an <actor> of the robot's links (visuals only) whose trajectory is the
 * simulated plan in log, for watching it in Gazebo classic. MG_EXIT_INPUT
 * when the robot is not in the world file itself (--robot) */
int mgExport_gazeboWorld(const mgWorld *world, const mgLog *log, FILE *fp, mgError *err);

#endif
