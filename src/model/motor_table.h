/* The motor table's rule across parameters (motor_table.c). */
#ifndef DOSE_MODEL_MOTOR_TABLE_H
#define DOSE_MODEL_MOTOR_TABLE_H

#include "model/tables.h"

struct dose_model;
struct dose_rule_report;

/* The rows cover the speeds a run passes through, 0 .. motor.sync_speed. */
void dose_motor_table_validate(const struct dose_model *m, struct dose_rule_report *r);

#endif /* DOSE_MODEL_MOTOR_TABLE_H */
