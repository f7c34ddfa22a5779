/* The cam law given as a table of the caller's (cam.law = table, dose_set_cam_table): a
 * periodic cubic spline of the lift over the turn (cam_table.c). */
#ifndef DOSE_DRIVES_CAM_TABLE_H
#define DOSE_DRIVES_CAM_TABLE_H

#include "model/drives/cam_law.h"
#include "model/model_internal.h"
#include "model/rules.h"

/* cam.law's label "table", after the built-in laws and the hook (cam_law.h) */
enum { CAM_TABLE = CAM_USER + 1 };

/* The law is the table (cam.law = table and a table is set). */
int dose_cam_uses_table(const dose_model_t *m);
/* s, ds/dphi, d2s/dphi2 of the table's lift at absolute angle phi (plunger.stroke spans its
 * range, its lowest row at 0), and d3s/dphi3 (s3 may be NULL). */
void dose_cam_table_lift(const dose_model_t *m, double phi, double s[3], double *s3);
/* The phases of the turn the table's rows make (rise from the lowest row to the highest ...):
 * start and length of each, as cam_data_t keeps them. */
void dose_cam_table_phases(const dose_model_t *m, double start[4], double length[4]);
/* cam.law = table needs a table; its lift's range must be plunger.stroke (to within 0.5 %). */
void dose_cam_table_validate(const dose_model_t *m, dose_rule_report_t *r);

#endif /* DOSE_DRIVES_CAM_TABLE_H */
