/* A recursive-descent reader that emits postfix operations, so that evaluating an expression
 * thousands of times (once per design of a study) is a loop over a small array with no parsing:
 *
 *     constraint := expr ("<=" | ">=" | "<" | ">") expr
 *     expr       := term (("+" | "-") term)*
 *     term       := unary (("*" | "/") unary)*
 *     unary      := ("-" | "+") unary | primary
 *     primary    := NUMBER | NAME | FUNCTION "(" expr ("," expr)* ")" | "(" expr ")"
 *
 * NUMBER is decimal with an optional fraction and exponent (no inf, nan or hex: a figure is
 * never meant by them). NAME is a letter or _ followed by letters, digits, _ and dots. */
#include "expr.h"
#include "edit_distance.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
    EXPR_OP_NUMBER, EXPR_OP_NAME, EXPR_OP_NEG, EXPR_OP_ADD, EXPR_OP_SUB, EXPR_OP_MUL, EXPR_OP_DIV,
    EXPR_OP_ABS, EXPR_OP_MIN, EXPR_OP_MAX
};

/* Deeper than any criterion a person writes; it bounds the evaluation stack. */
enum { MAX_DEPTH = 64, MAX_NAME = 128 };

typedef struct parser {
    const char *text;
    size_t pos;
    const char *const *names;
    size_t nnames;
    expr_t *out;
    size_t capacity;
    int depth;            /* stack depth after the operations emitted so far */
    int nesting;          /* parentheses and unary operators open */
    char *err;
    size_t errsize;
    int failed;
} parser_t;

static int column(size_t pos) { return (int)pos + 1; }

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void fail_at(parser_t *p, size_t pos, const char *fmt, ...)
{
    if (p->failed) return;
    p->failed = 1;
    int n = snprintf(p->err, p->errsize, "column %d: ", column(pos));
    if (n < 0 || (size_t)n >= p->errsize) return;
    va_list args;
    va_start(args, fmt);
    vsnprintf(p->err + n, p->errsize - (size_t)n, fmt, args);
    va_end(args);
}

static void skip_space(parser_t *p)
{
    while (p->text[p->pos] == ' ' || p->text[p->pos] == '\t') p->pos++;
}

static int emit(parser_t *p, int code, int arg, double value, size_t pos)
{
    if (p->failed) return -1;
    if (p->out->nops == p->capacity) {
        size_t capacity = p->capacity ? 2 * p->capacity : 16;
        expr_op_t *ops = realloc(p->out->ops, capacity * sizeof *ops);
        if (ops == NULL) {
            fail_at(p, pos, "out of memory");
            return -1;
        }
        p->out->ops = ops, p->capacity = capacity;
    }
    p->out->ops[p->out->nops++] = (expr_op_t){code, arg, value, column(pos)};
    int pushes = code == EXPR_OP_NUMBER || code == EXPR_OP_NAME;
    int pops = code == EXPR_OP_NEG || code == EXPR_OP_ABS ? 1 : code == EXPR_OP_MIN || code == EXPR_OP_MAX ? arg
               : pushes ? 0 : 2;
    p->depth += (pushes ? 1 : 0) - pops + (pushes ? 0 : 1);
    if (p->depth > p->out->depth) p->out->depth = p->depth;
    if (p->out->depth > MAX_DEPTH) {
        fail_at(p, pos, "the expression nests more than %d levels deep", MAX_DEPTH);
        return -1;
    }
    return 0;
}

static int is_name_start(char c) { return isalpha((unsigned char)c) || c == '_'; }
static int is_name_char(char c) { return isalnum((unsigned char)c) || c == '_' || c == '.'; }

static void unknown_name(parser_t *p, const char *name, size_t pos)
{
    size_t best = (size_t)-1, best_k = 0;
    for (size_t k = 0; k < p->nnames; k++) {
        size_t d = edit_distance(name, p->names[k]);
        if (d < best) best = d, best_k = k;
    }
    if (best <= 2 || (best <= 4 && strlen(name) >= 10)) {
        fail_at(p, pos, "unknown figure '%s' (did you mean '%s'?)", name, p->names[best_k]);
        return;
    }
    char list[2048];
    size_t used = 0;
    list[0] = '\0';
    for (size_t k = 0; k < p->nnames && used + 1 < sizeof list; k++) {
        int n = snprintf(list + used, sizeof list - used, "%s%s", k ? ", " : "", p->names[k]);
        if (n < 0) break;
        used += (size_t)n;
    }
    fail_at(p, pos, "unknown figure '%s' (figures: %s)", name, list);
}

static void parse_expr(parser_t *p);

/* A decimal number: digits, an optional fraction, an optional exponent. */
static size_t number_length(const char *s)
{
    size_t n = 0, digits = 0;
    while (isdigit((unsigned char)s[n])) n++, digits++;
    if (s[n] == '.') {
        n++;
        while (isdigit((unsigned char)s[n])) n++, digits++;
    }
    if (digits == 0) return 0;
    if (s[n] == 'e' || s[n] == 'E') {
        size_t e = n + 1;
        if (s[e] == '+' || s[e] == '-') e++;
        if (isdigit((unsigned char)s[e])) {
            while (isdigit((unsigned char)s[e])) e++;
            n = e;
        }
    }
    return n;
}

static void describe_token(const parser_t *p, size_t pos, char *out, size_t size)
{
    const char *s = p->text + pos;
    if (*s == '\0') {
        snprintf(out, size, "the end");
        return;
    }
    size_t n = 1;
    if ((s[0] == '<' || s[0] == '>') && s[1] == '=') n = 2;
    snprintf(out, size, "'%.*s'", (int)n, s);
}

static void expected(parser_t *p, const char *what)
{
    char found[16];
    describe_token(p, p->pos, found, sizeof found);
    fail_at(p, p->pos, "expected %s, found %s", what, found);
}

static void parse_call(parser_t *p, const char *name, size_t at)
{
    int code = strcmp(name, "abs") == 0 ? EXPR_OP_ABS : strcmp(name, "min") == 0 ? EXPR_OP_MIN
               : strcmp(name, "max") == 0 ? EXPR_OP_MAX : -1;
    if (code < 0) {
        fail_at(p, at, "unknown function '%s' (functions: abs, min, max)", name);
        return;
    }
    p->pos++; /* '(' */
    int nargs = 0;
    for (;;) {
        parse_expr(p);
        if (p->failed) return;
        nargs++;
        skip_space(p);
        if (p->text[p->pos] == ',') {
            p->pos++;
            continue;
        }
        if (p->text[p->pos] != ')') {
            expected(p, "',' or ')'");
            return;
        }
        p->pos++;
        break;
    }
    if (code == EXPR_OP_ABS && nargs != 1) {
        fail_at(p, at, "abs takes one argument, not %d", nargs);
        return;
    }
    if (code != EXPR_OP_ABS && nargs < 2) {
        fail_at(p, at, "%s takes two or more arguments", name);
        return;
    }
    emit(p, code, nargs, 0.0, at);
}

static void parse_name(parser_t *p)
{
    size_t at = p->pos, n = 0;
    while (is_name_char(p->text[p->pos + n])) n++;
    char name[MAX_NAME];
    snprintf(name, sizeof name, "%.*s", (int)n, p->text + at);
    if (n >= sizeof name) {
        fail_at(p, at, "a name of more than %d characters", MAX_NAME - 1);
        return;
    }
    p->pos += n;
    skip_space(p);
    if (p->text[p->pos] == '(') {
        parse_call(p, name, at);
        return;
    }
    for (size_t k = 0; k < p->nnames; k++)
        if (strcmp(p->names[k], name) == 0) {
            emit(p, EXPR_OP_NAME, (int)k, 0.0, at);
            return;
        }
    if (strcmp(name, "abs") == 0 || strcmp(name, "min") == 0 || strcmp(name, "max") == 0) {
        fail_at(p, at, "%s is a function: %s(...)", name, name);
        return;
    }
    unknown_name(p, name, at);
}

static void parse_primary(parser_t *p)
{
    skip_space(p);
    size_t at = p->pos;
    char c = p->text[at];
    size_t n = number_length(p->text + at);
    if (n > 0) {
        char buf[64];
        if (n >= sizeof buf) {
            fail_at(p, at, "a number of more than 63 characters");
            return;
        }
        memcpy(buf, p->text + at, n);
        buf[n] = '\0';
        double v = strtod(buf, NULL);
        if (!isfinite(v)) {
            fail_at(p, at, "the number %s is too large", buf);
            return;
        }
        p->pos += n;
        if (is_name_start(p->text[p->pos])) {
            fail_at(p, p->pos, "a number runs into a name after '%s'; write a * between them", buf);
            return;
        }
        emit(p, EXPR_OP_NUMBER, 0, v, at);
    } else if (is_name_start(c)) {
        parse_name(p);
    } else if (c == '(') {
        p->pos++;
        parse_expr(p);
        if (p->failed) return;
        skip_space(p);
        if (p->text[p->pos] != ')') {
            char found[16];
            describe_token(p, p->pos, found, sizeof found);
            fail_at(p, p->pos, "expected ')' to close the '(' of column %d, found %s", column(at), found);
            return;
        }
        p->pos++;
    } else {
        expected(p, "a number, a figure, a function or '('");
    }
}

static void parse_unary(parser_t *p)
{
    skip_space(p);
    char c = p->text[p->pos];
    if (c == '-' || c == '+') {
        size_t at = p->pos++;
        if (++p->nesting > MAX_DEPTH) {
            fail_at(p, at, "the expression nests more than %d levels deep", MAX_DEPTH);
            return;
        }
        parse_unary(p);
        p->nesting--;
        if (c == '-') emit(p, EXPR_OP_NEG, 0, 0.0, at);
        return;
    }
    if (c == '(' && ++p->nesting > MAX_DEPTH) {
        fail_at(p, p->pos, "the expression nests more than %d levels deep", MAX_DEPTH);
        return;
    }
    parse_primary(p);
    if (c == '(') p->nesting--;
}

static void parse_term(parser_t *p)
{
    parse_unary(p);
    for (;;) {
        if (p->failed) return;
        skip_space(p);
        char c = p->text[p->pos];
        if (c != '*' && c != '/') return;
        size_t at = p->pos++;
        parse_unary(p);
        emit(p, c == '*' ? EXPR_OP_MUL : EXPR_OP_DIV, 0, 0.0, at);
    }
}

static void parse_expr(parser_t *p)
{
    parse_term(p);
    for (;;) {
        if (p->failed) return;
        skip_space(p);
        char c = p->text[p->pos];
        if (c != '+' && c != '-') return;
        size_t at = p->pos++;
        parse_term(p);
        emit(p, c == '+' ? EXPR_OP_ADD : EXPR_OP_SUB, 0, 0.0, at);
    }
}

static int comparison_at(const char *s, expr_cmp_t *cmp)
{
    if (s[0] == '<' && s[1] == '=') return *cmp = EXPR_LE, 2;
    if (s[0] == '>' && s[1] == '=') return *cmp = EXPR_GE, 2;
    if (s[0] == '<') return *cmp = EXPR_LT, 1;
    if (s[0] == '>') return *cmp = EXPR_GT, 1;
    return 0;
}

/* Parse one side into out, starting at *pos; the text after it is left at *pos. */
static int parse_side(const char *text, size_t *pos, const char *const *names, size_t nnames, expr_t *out, char *err,
                      size_t errsize)
{
    memset(out, 0, sizeof *out);
    parser_t p = {text, *pos, names, nnames, out, 0, 0, 0, err, errsize, 0};
    skip_space(&p);
    if (p.text[p.pos] == '\0') {
        fail_at(&p, p.pos, "%s", *pos == 0 ? "the expression is empty" : "expected an expression after the comparison");
    } else {
        parse_expr(&p);
    }
    skip_space(&p);
    *pos = p.pos;
    if (p.failed) {
        expr_free(out);
        return -1;
    }
    return 0;
}

int expr_parse(const char *text, const char *const *names, size_t nnames, expr_t *out, char *err, size_t errsize)
{
    size_t pos = 0;
    if (parse_side(text, &pos, names, nnames, out, err, errsize) != 0) return -1;
    if (text[pos] == '\0') return 0;
    expr_cmp_t cmp;
    if (comparison_at(text + pos, &cmp))
        snprintf(err, errsize, "column %d: a comparison ('%s') belongs in a constraint, not in the criterion",
                 (int)pos + 1, expr_cmp_text(cmp));
    else if (text[pos] == ')')
        snprintf(err, errsize, "column %d: ')' without a '(' before it", (int)pos + 1);
    else
        snprintf(err, errsize, "column %d: expected an operator (+ - * /), found '%c'", (int)pos + 1, text[pos]);
    expr_free(out);
    return -1;
}

int constraint_parse(const char *text, const char *const *names, size_t nnames, constraint_t *out, char *err,
                     size_t errsize)
{
    memset(out, 0, sizeof *out);
    size_t pos = 0;
    if (parse_side(text, &pos, names, nnames, &out->lhs, err, errsize) != 0) return -1;
    int n = comparison_at(text + pos, &out->cmp);
    if (n == 0) {
        if (text[pos] == '=' || (text[pos] == '!' && text[pos + 1] == '='))
            snprintf(err, errsize, "column %d: a constraint compares with <=, >=, < or > (an equality is "
                     "two of them, or a criterion such as abs(a - b))", (int)pos + 1);
        else if (text[pos] == '\0')
            snprintf(err, errsize, "column %d: a constraint needs a comparison: <=, >=, < or > "
                     "(e.g. p_disp_max <= 12e6)", (int)pos + 1);
        else if (text[pos] == ')')
            snprintf(err, errsize, "column %d: ')' without a '(' before it", (int)pos + 1);
        else
            snprintf(err, errsize, "column %d: expected an operator or a comparison, found '%c'", (int)pos + 1,
                     text[pos]);
        constraint_free(out);
        return -1;
    }
    pos += (size_t)n;
    if (parse_side(text, &pos, names, nnames, &out->rhs, err, errsize) != 0) {
        constraint_free(out);
        return -1;
    }
    if (text[pos] != '\0') {
        expr_cmp_t second;
        if (comparison_at(text + pos, &second))
            snprintf(err, errsize, "column %d: one comparison per constraint (write 'a <= b' and 'b <= c' apart)",
                     (int)pos + 1);
        else if (text[pos] == ')')
            snprintf(err, errsize, "column %d: ')' without a '(' before it", (int)pos + 1);
        else
            snprintf(err, errsize, "column %d: expected an operator (+ - * /), found '%c'", (int)pos + 1, text[pos]);
        constraint_free(out);
        return -1;
    }
    return 0;
}

double expr_eval(const expr_t *e, const double *values)
{
    double stack[MAX_DEPTH + 1];
    int top = 0;
    for (size_t k = 0; k < e->nops; k++) {
        const expr_op_t *op = &e->ops[k];
        switch (op->code) {
        case EXPR_OP_NUMBER: stack[top++] = op->value; break;
        case EXPR_OP_NAME: stack[top++] = values[op->arg]; break;
        case EXPR_OP_NEG: stack[top - 1] = -stack[top - 1]; break;
        case EXPR_OP_ABS: stack[top - 1] = fabs(stack[top - 1]); break;
        case EXPR_OP_ADD: top--, stack[top - 1] += stack[top]; break;
        case EXPR_OP_SUB: top--, stack[top - 1] -= stack[top]; break;
        case EXPR_OP_MUL: top--, stack[top - 1] *= stack[top]; break;
        case EXPR_OP_DIV: top--, stack[top - 1] /= stack[top]; break;
        case EXPR_OP_MIN:
        case EXPR_OP_MAX: {
            /* NaN wins: a figure that has no value must not vanish behind the others */
            double r = stack[top - op->arg];
            for (int i = 1; i < op->arg; i++) {
                double v = stack[top - op->arg + i];
                if (isnan(v) || isnan(r)) r = (double)NAN;
                else if (op->code == EXPR_OP_MIN ? v < r : v > r) r = v;
            }
            top -= op->arg;
            stack[top++] = r;
            break;
        }
        }
    }
    return top == 1 ? stack[0] : (double)NAN;
}

double constraint_margin(const constraint_t *c, const double *values, double *lhs_value, double *rhs_value)
{
    double a = expr_eval(&c->lhs, values), b = expr_eval(&c->rhs, values);
    if (lhs_value != NULL) *lhs_value = a;
    if (rhs_value != NULL) *rhs_value = b;
    return c->cmp == EXPR_LE || c->cmp == EXPR_LT ? b - a : a - b;
}

int constraint_met(const constraint_t *c, double margin)
{
    if (isnan(margin)) return 0;
    return c->cmp == EXPR_LT || c->cmp == EXPR_GT ? margin > 0.0 : margin >= 0.0;
}

int expr_uses(const expr_t *e, int index)
{
    for (size_t k = 0; k < e->nops; k++)
        if (e->ops[k].code == EXPR_OP_NAME && e->ops[k].arg == index) return e->ops[k].column;
    return 0;
}

int constraint_uses(const constraint_t *c, int index)
{
    int a = expr_uses(&c->lhs, index);
    return a ? a : expr_uses(&c->rhs, index);
}

const char *expr_cmp_text(expr_cmp_t cmp)
{
    switch (cmp) {
    case EXPR_LE: return "<=";
    case EXPR_GE: return ">=";
    case EXPR_LT: return "<";
    case EXPR_GT: return ">";
    }
    return "?";
}

void expr_free(expr_t *e)
{
    free(e->ops);
    memset(e, 0, sizeof *e);
}

void constraint_free(constraint_t *c)
{
    expr_free(&c->lhs);
    expr_free(&c->rhs);
}
