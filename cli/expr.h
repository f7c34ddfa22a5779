/* The expression reader of --minimize, --subject-to and --require: numbers, names, + - * /,
 * unary minus, abs(x), min(a, b, ...), max(a, b, ...) and parentheses; a constraint is two
 * expressions joined by one of <=, >=, <, >. Names are resolved against a table the caller
 * gives (the figures of cli/criterion.c); python/dosing/expr.py reads the same grammar. */
#ifndef DOSESIM_EXPR_H
#define DOSESIM_EXPR_H

#include <stddef.h>

typedef struct expr_op {
    int code;     /* EXPR_OP_* (expr.c) */
    int arg;      /* variable index, or argument count of min/max */
    double value; /* the number of a constant */
    int column;   /* 1-based column of the token in the text */
} expr_op_t;

/* A compiled expression: postfix operations over a table of names. */
typedef struct expr {
    expr_op_t *ops;
    size_t nops;
    int depth; /* stack depth the evaluation needs */
} expr_t;

typedef enum { EXPR_LE, EXPR_GE, EXPR_LT, EXPR_GT } expr_cmp_t;

typedef struct constraint {
    expr_t lhs, rhs;
    expr_cmp_t cmp;
} constraint_t;

/* Compile text against names[0..nnames-1]. Returns 0, or -1 with err = "column N: what is wrong"
 * (an unknown name is named, with the nearest known one or the list of them). */
int expr_parse(const char *text, const char *const *names, size_t nnames, expr_t *out, char *err, size_t errsize);
/* Compile "EXPR CMP EXPR". Same contract as expr_parse. */
int constraint_parse(const char *text, const char *const *names, size_t nnames, constraint_t *out, char *err,
                     size_t errsize);
/* The value for values[i] of names[i]; NaN where an operation has no finite meaning is kept
 * (x/0 gives inf or NaN as IEEE does; the caller decides what a non-finite value means). */
double expr_eval(const expr_t *e, const double *values);
/* How far the constraint is met: >= 0 met (> 0 for < and >), < 0 violated, by that much.
 * lhs <= rhs: rhs - lhs; lhs >= rhs: lhs - rhs. *lhs_value and *rhs_value may be NULL. */
double constraint_margin(const constraint_t *c, const double *values, double *lhs_value, double *rhs_value);
/* Whether the margin meets the comparison (NaN never does). */
int constraint_met(const constraint_t *c, double margin);
/* The first column where names[index] is used, or 0 if it is not. */
int expr_uses(const expr_t *e, int index);
int constraint_uses(const constraint_t *c, int index);
/* "<=", ">=", "<", ">" */
const char *expr_cmp_text(expr_cmp_t cmp);
void expr_free(expr_t *e);
void constraint_free(constraint_t *c);

#endif
