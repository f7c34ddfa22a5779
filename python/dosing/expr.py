"""The expression reader of criteria and requirements, the grammar of dosesim's cli/expr.c::

    constraint := expr ("<=" | ">=" | "<" | ">") expr
    expr       := term (("+" | "-") term)*
    term       := unary (("*" | "/") unary)*
    unary      := ("-" | "+") unary | primary
    primary    := NUMBER | NAME | FUNCTION "(" expr ("," expr)* ")" | "(" expr ")"

NUMBER is decimal (digits, an optional fraction and exponent; no inf, nan or hex); NAME is a letter or _
then letters, digits, _ and dots; the functions are abs, min and max. Errors are ``ExpressionError`` with the
same messages as the command line's, "column N: ...", tested against the same cases
(tests/expr_cases.txt).
"""
import math
import re

MAX_DEPTH = 64
MAX_NAME = 128
_NUMBER = re.compile(r"(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*")
_COMPARISONS = ("<=", ">=", "<", ">")


class ExpressionError(ValueError):
    """An expression or a constraint that cannot be read; ``column`` is 1-based."""

    def __init__(self, column, message):
        super().__init__("column %d: %s" % (column, message))
        self.column = column


def _edit_distance(a, b):
    row = list(range(len(b) + 1))
    for i in range(1, len(a) + 1):
        diagonal, row[0] = row[0], i
        for j in range(1, len(b) + 1):
            above = row[j]
            row[j] = min(diagonal + (a[i - 1] != b[j - 1]), above + 1, row[j - 1] + 1)
            diagonal = above
    return row[len(b)]


class Expression:
    """A compiled expression: call it with a mapping of the names' values."""

    def __init__(self, text, tree, names_used):
        self.text, self._tree, self.names = text, tree, names_used

    def __call__(self, values):
        return _eval(self._tree, values)

    def uses(self, name):
        """The first column where name is used, or 0."""
        return self.names.get(name, 0)


class Constraint:
    """lhs cmp rhs; ``margin(values)`` is >= 0 where met (> 0 for < and >), as the command line's."""

    def __init__(self, text, lhs, cmp, rhs):
        self.text, self.lhs, self.cmp, self.rhs = text, lhs, cmp, rhs

    def sides(self, values):
        return self.lhs(values), self.rhs(values)

    def margin(self, values):
        a, b = self.sides(values)
        return b - a if self.cmp in ("<=", "<") else a - b

    def met(self, margin):
        if math.isnan(margin):
            return False
        return margin > 0 if self.cmp in ("<", ">") else margin >= 0

    def uses(self, name):
        return self.lhs.uses(name) or self.rhs.uses(name)


def _eval(node, values):
    kind = node[0]
    if kind == "num":
        return node[1]
    if kind == "name":
        return float(values[node[1]])
    if kind == "neg":
        return -_eval(node[1], values)
    if kind == "abs":
        return abs(_eval(node[1][0], values))
    if kind in ("min", "max"):
        args = [_eval(a, values) for a in node[1]]
        if any(math.isnan(a) for a in args):
            return math.nan  # a figure with no value must not vanish behind the others
        return min(args) if kind == "min" else max(args)
    a, b = _eval(node[1], values), _eval(node[2], values)
    if kind == "+":
        return a + b
    if kind == "-":
        return a - b
    if kind == "*":
        return a * b
    if b == 0.0:  # IEEE, as C: x/0 is +-inf, 0/0 NaN
        return math.nan if a == 0.0 or math.isnan(a) else math.copysign(math.inf, a) * math.copysign(1.0, b)
    return a / b


class _Parser:
    def __init__(self, text, names, pos):
        self.text, self.names, self.pos = text, list(names), pos
        self.used, self.nesting, self.depth, self.max_depth = {}, 0, 0, 0

    def fail(self, pos, message):
        raise ExpressionError(pos + 1, message)

    def peek(self):
        return self.text[self.pos] if self.pos < len(self.text) else ""

    def skip_space(self):
        while self.peek() in (" ", "\t") and self.peek():
            self.pos += 1

    def push(self, change, pos):
        self.depth += change
        self.max_depth = max(self.max_depth, self.depth)
        if self.max_depth > MAX_DEPTH:
            self.fail(pos, "the expression nests more than %d levels deep" % MAX_DEPTH)

    def found(self, pos):
        if pos >= len(self.text):
            return "the end"
        s = self.text[pos:pos + 2]
        return "'%s'" % (s if s in ("<=", ">=") else self.text[pos])

    def expected(self, what):
        self.fail(self.pos, "expected %s, found %s" % (what, self.found(self.pos)))

    def expr(self):
        node = self.term()
        while True:
            self.skip_space()
            c = self.peek()
            if c not in ("+", "-") or not c:
                return node
            at = self.pos
            self.pos += 1
            node = (c, node, self.term())
            self.push(-1, at)

    def term(self):
        node = self.unary()
        while True:
            self.skip_space()
            c = self.peek()
            if c not in ("*", "/") or not c:
                return node
            at = self.pos
            self.pos += 1
            node = (c, node, self.unary())
            self.push(-1, at)

    def unary(self):
        self.skip_space()
        c = self.peek()
        if c in ("-", "+") and c:
            at = self.pos
            self.pos += 1
            self.nesting += 1
            if self.nesting > MAX_DEPTH:
                self.fail(at, "the expression nests more than %d levels deep" % MAX_DEPTH)
            node = self.unary()
            self.nesting -= 1
            return ("neg", node) if c == "-" else node
        if c == "(":
            self.nesting += 1
            if self.nesting > MAX_DEPTH:
                self.fail(self.pos, "the expression nests more than %d levels deep" % MAX_DEPTH)
            node = self.primary()
            self.nesting -= 1
            return node
        return self.primary()

    def primary(self):
        self.skip_space()
        at = self.pos
        m = _NUMBER.match(self.text, at)
        if m:
            text = m.group(0)
            if len(text) >= 64:
                self.fail(at, "a number of more than 63 characters")
            value = float(text)
            if math.isinf(value):
                self.fail(at, "the number %s is too large" % text)
            self.pos = m.end()
            if _NAME.match(self.text, self.pos) and not self.peek().isdigit():
                self.fail(self.pos, "a number runs into a name after '%s'; write a * between them" % text)
            self.push(1, at)
            return ("num", value)
        m = _NAME.match(self.text, at)
        if m:
            return self.name(m)
        if self.peek() == "(":
            self.pos += 1
            node = self.expr()
            self.skip_space()
            if self.peek() != ")":
                self.fail(self.pos, "expected ')' to close the '(' of column %d, found %s" % (at + 1, self.found(self.pos)))
            self.pos += 1
            return node
        self.expected("a number, a figure, a function or '('")

    def name(self, m):
        at, name = m.start(), m.group(0)
        if len(name) >= MAX_NAME:
            self.fail(at, "a name of more than %d characters" % (MAX_NAME - 1))
        self.pos = m.end()
        self.skip_space()
        if self.peek() == "(":
            return self.call(name, at)
        if name in self.names:
            self.used.setdefault(name, at + 1)
            self.push(1, at)
            return ("name", name)
        if name in ("abs", "min", "max"):
            self.fail(at, "%s is a function: %s(...)" % (name, name))
        best = min(self.names, key=lambda n: _edit_distance(name, n)) if self.names else None
        distance = _edit_distance(name, best) if best else 99
        if distance <= 2 or (distance <= 4 and len(name) >= 10):
            self.fail(at, "unknown figure '%s' (did you mean '%s'?)" % (name, best))
        self.fail(at, "unknown figure '%s' (figures: %s)" % (name, ", ".join(self.names)))

    def call(self, name, at):
        if name not in ("abs", "min", "max"):
            self.fail(at, "unknown function '%s' (functions: abs, min, max)" % name)
        self.pos += 1
        args = []
        while True:
            args.append(self.expr())
            self.skip_space()
            if self.peek() == ",":
                self.pos += 1
                continue
            if self.peek() != ")":
                self.expected("',' or ')'")
            self.pos += 1
            break
        if name == "abs" and len(args) != 1:
            self.fail(at, "abs takes one argument, not %d" % len(args))
        if name != "abs" and len(args) < 2:
            self.fail(at, "%s takes two or more arguments" % name)
        self.push(1 - len(args), at)
        return (name, args)


def _comparison_at(text, pos):
    for c in _COMPARISONS:
        if text.startswith(c, pos):
            return c
    return None


def _side(text, pos, names, first):
    p = _Parser(text, names, pos)
    p.skip_space()
    if p.pos >= len(text):
        p.fail(p.pos, "the expression is empty" if first else "expected an expression after the comparison")
    tree = p.expr()
    p.skip_space()
    return Expression(text, tree, p.used), p.pos


def parse(text, names):
    """Compile a criterion over names (an iterable of figure names); raises ExpressionError."""
    e, pos = _side(text, 0, names, True)
    if pos >= len(text):
        return e
    cmp = _comparison_at(text, pos)
    if cmp:
        raise ExpressionError(pos + 1, "a comparison ('%s') belongs in a constraint, not in the criterion" % cmp)
    if text[pos] == ")":
        raise ExpressionError(pos + 1, "')' without a '(' before it")
    raise ExpressionError(pos + 1, "expected an operator (+ - * /), found '%s'" % text[pos])


def parse_constraint(text, names):
    """Compile "EXPR CMP EXPR"; raises ExpressionError."""
    lhs, pos = _side(text, 0, names, True)
    cmp = _comparison_at(text, pos)
    if cmp is None:
        if text[pos:pos + 1] == "=" or text[pos:pos + 2] == "!=":
            raise ExpressionError(pos + 1, "a constraint compares with <=, >=, < or > (an equality is two of them, "
                                           "or a criterion such as abs(a - b))")
        if pos >= len(text):
            raise ExpressionError(pos + 1, "a constraint needs a comparison: <=, >=, < or > (e.g. p_disp_max <= 12e6)")
        if text[pos] == ")":
            raise ExpressionError(pos + 1, "')' without a '(' before it")
        raise ExpressionError(pos + 1, "expected an operator or a comparison, found '%s'" % text[pos])
    rhs, end = _side(text, pos + len(cmp), names, False)
    if end < len(text):
        if _comparison_at(text, end):
            raise ExpressionError(end + 1, "one comparison per constraint (write 'a <= b' and 'b <= c' apart)")
        if text[end] == ")":
            raise ExpressionError(end + 1, "')' without a '(' before it")
        raise ExpressionError(end + 1, "expected an operator (+ - * /), found '%s'" % text[end])
    return Constraint(text.strip(), lhs, cmp, rhs)
