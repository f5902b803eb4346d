/* Internal to export: the ROS 2 program of `microga export --format ros2`
 * (export_ros2.c), called by mgExport_write. */
#ifndef MICROGA_EXPORT_INT_H
#define MICROGA_EXPORT_INT_H

#include <stdio.h>

#include "microga/export.h"

/* writes a Python rclpy node driving plan on geometry_msgs/Twist; plan and
 * cal are checked by the caller. Every string written is printable ASCII:
 * names from info reach only '#' comments, sanitised. */
void mgExport_writeRos2(const mgPlan *plan, const mgExportInfo *info, const mgCalibration *cal,
                        FILE *fp);

#endif
