/* A minimal, independent implementation of the map T = A o sigma of
 * M. Blank, "Hysteresis phenomenon in deterministic traffic flows",
 * J. Stat. Phys. 120 (2005) 627, arXiv:math/0408240, Section 1, (e:maps):
 *
 *   (sigma x)_i = x_{i_-}  if i_- + [x_{i_-}] = i, else -1 (a hole);
 *   (A x)_i     = min{x_i + a, i_+ - i - 1, v} at a particle, holes stay -1.
 *
 * Written from the paper, not from the Python code.  Ring (period L) and line (the
 * window of Z from site 0; the result grows to the right to hold every particle).
 * a and v are rationals p/q; velocities are integers in units of 1/Q, Q the lcm of every
 * denominator of the request, so all arithmetic is exact in 64-bit integers.
 *
 * Speaks the JSON-lines protocol of docs/CONFORMANCE.md on stdin/stdout: it answers
 * "step" and "steps" and says "unsupported" to every other op.
 *
 *   cc -O2 -o blank_step blank_step.c
 *   blank-traffic conformance -- ./blank_step
 */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_KEYS 32
#define MAX_LINE (1 << 20)
#define LIMIT 1000000000LL /* refuse denominators and sizes beyond this: no overflow */

typedef long long i64;

/* ---- a tiny reader for one flat JSON object per line ------------------------------- */

typedef struct {
    char key[32];
    char *value; /* string contents (still escaped), or the raw text of a number etc. */
    int is_string;
} Field;

static Field fields[MAX_KEYS];
static int n_fields;

static char *skip_ws(char *p) {
    while (*p && isspace((unsigned char)*p)) p++;
    return p;
}

/* p at the opening quote; returns the char after the closing quote, and NUL-terminates
 * the contents in place (escapes are kept: ids are echoed back byte for byte). */
static char *read_string(char *p, char **out) {
    p++;
    *out = p;
    while (*p && *p != '"') {
        if (*p == '\\' && p[1]) p++;
        p++;
    }
    if (*p != '"') return NULL;
    *p = '\0';
    return p + 1;
}

/* Skip a nested array or object (not used by requests this program answers). */
static char *skip_nested(char *p) {
    int depth = 0;
    for (; *p; p++) {
        if (*p == '"') {
            char *dummy;
            p = read_string(p, &dummy);
            if (!p) return NULL;
            p--;
        } else if (*p == '[' || *p == '{') {
            depth++;
        } else if (*p == ']' || *p == '}') {
            if (--depth == 0) return p + 1;
        }
    }
    return NULL;
}

static int parse_object(char *p) {
    n_fields = 0;
    p = skip_ws(p);
    if (*p++ != '{') return 0;
    p = skip_ws(p);
    if (*p == '}') return 1;
    for (;;) {
        char *key, *value;
        p = skip_ws(p);
        if (*p != '"' || !(p = read_string(p, &key))) return 0;
        p = skip_ws(p);
        if (*p++ != ':') return 0;
        p = skip_ws(p);
        int is_string = *p == '"';
        char *term = NULL; /* where a number or literal ends: terminated below */
        if (is_string) {
            if (!(p = read_string(p, &value))) return 0;
        } else if (*p == '[' || *p == '{') {
            value = p;
            if (!(p = skip_nested(p))) return 0;
            is_string = -1; /* skipped */
        } else {
            value = p;
            while (*p && *p != ',' && *p != '}' && !isspace((unsigned char)*p)) p++;
            term = p;
        }
        p = skip_ws(p);
        char next = *p;
        if (term) *term = '\0';
        if (n_fields < MAX_KEYS && strlen(key) < sizeof fields[0].key) {
            strcpy(fields[n_fields].key, key);
            fields[n_fields].value = value;
            fields[n_fields].is_string = is_string;
            n_fields++;
        }
        if (next == ',') {
            p++;
            continue;
        }
        return next == '}';
    }
}

static const char *get(const char *key) {
    for (int k = 0; k < n_fields; k++)
        if (strcmp(fields[k].key, key) == 0 && fields[k].is_string >= 0) return fields[k].value;
    return NULL;
}

/* ---- exact rationals ---------------------------------------------------------------- */

static i64 gcd(i64 a, i64 b) {
    if (a < 0) a = -a;
    while (b) {
        i64 t = a % b;
        a = b;
        b = t;
    }
    return a;
}

/* "p" or "p/q" with p >= 0 (or -1 for a hole written "-1"); returns 0 on bad input. */
static int parse_rational(const char *s, i64 *num, i64 *den) {
    char *end;
    *num = strtoll(s, &end, 10);
    *den = 1;
    if (end == s) return 0;
    if (*end == '/') {
        const char *d = end + 1;
        *den = strtoll(d, &end, 10);
        if (end == d || *den <= 0) return 0;
    }
    if (*end != '\0' || *num > LIMIT || *den > LIMIT || *num < -1) return 0;
    i64 g = gcd(*num, *den);
    if (g > 1) {
        *num /= g;
        *den /= g;
    }
    return 1;
}

/* ---- the model ---------------------------------------------------------------------- */

typedef struct {
    i64 *vel;    /* velocity in units of 1/Q, or -1 for a hole */
    i64 length;  /* number of sites */
} Config;

static i64 lcm_checked(i64 a, i64 b, int *ok) {
    i64 l = a / gcd(a, b) * b;
    if (l > LIMIT) *ok = 0;
    return l;
}

/* Tokens of x as (num, den); sets *count; returns NULL on a bad token. */
static i64 *read_tokens(const char *x, i64 *count) {
    i64 cap = 16, n = 0;
    i64 *pairs = malloc(2 * cap * sizeof *pairs);
    const char *p = x;
    char token[64];
    while (*p) {
        while (*p == ' ') p++;
        if (!*p) break;
        int len = 0;
        while (p[len] && p[len] != ' ') len++;
        if (len >= (int)sizeof token) {
            free(pairs);
            return NULL;
        }
        memcpy(token, p, len);
        token[len] = '\0';
        p += len;
        if (n == cap) {
            cap *= 2;
            pairs = realloc(pairs, 2 * cap * sizeof *pairs);
        }
        if (strcmp(token, ".") == 0) {
            pairs[2 * n] = -1;
            pairs[2 * n + 1] = 1;
        } else if (!parse_rational(token, &pairs[2 * n], &pairs[2 * n + 1])) {
            free(pairs);
            return NULL;
        }
        n++;
    }
    *count = n;
    return pairs;
}

/* sigma: every particle moves by the integer part of its velocity (e:maps). */
static Config shift(Config x, i64 q, int ring) {
    i64 size = x.length;
    if (!ring)
        for (i64 i = 0; i < x.length; i++)
            if (x.vel[i] >= 0 && i + x.vel[i] / q + 1 > size) size = i + x.vel[i] / q + 1;
    Config out = {malloc((size ? size : 1) * sizeof(i64)), size};
    for (i64 i = 0; i < size; i++) out.vel[i] = -1;
    for (i64 i = 0; i < x.length; i++)
        if (x.vel[i] >= 0) out.vel[ring ? (i + x.vel[i] / q) % size : i + x.vel[i] / q] = x.vel[i];
    return out;
}

/* A: x_i -> min{x_i + a, i_+ - i - 1, v} with i_+ the next particle (e:maps). */
static void accelerate(Config x, i64 a, i64 v, i64 q, int ring) {
    i64 first = -1, prev = -1;
    for (i64 i = 0; i < x.length; i++) {
        if (x.vel[i] < 0) continue;
        if (prev >= 0) {
            i64 room = (i - prev - 1) * q, z = x.vel[prev] + a;
            x.vel[prev] = z < room ? (z < v ? z : v) : (room < v ? room : v);
        } else {
            first = i;
        }
        prev = i;
    }
    if (prev < 0) return;
    i64 z = x.vel[prev] + a, cap = z < v ? z : v;
    if (ring) {
        i64 room = (first + x.length - prev - 1) * q; /* a lone particle: its own successor */
        if (room < cap) cap = room;
    }
    x.vel[prev] = cap;
}

static void print_config(Config x, i64 q) {
    for (i64 i = 0; i < x.length; i++) {
        if (i) putchar(' ');
        if (x.vel[i] < 0) {
            putchar('.');
            continue;
        }
        i64 g = gcd(x.vel[i], q), n = x.vel[i] / g, d = q / g;
        if (d == 1)
            printf("%lld", n);
        else
            printf("%lld/%lld", n, d);
    }
}

static void respond_error(const char *id, const char *message) {
    printf("{\"id\": \"%s\", \"error\": \"%s\"}\n", id, message);
}

static void answer(void) {
    const char *id = get("id"), *op = get("op");
    if (!id) id = "";
    if (!op || (strcmp(op, "step") != 0 && strcmp(op, "steps") != 0)) {
        printf("{\"id\": \"%s\", \"unsupported\": true}\n", id);
        return;
    }
    const char *boundary = get("boundary"), *sa = get("a"), *sv = get("v"), *sx = get("x");
    const char *sk = get("k");
    i64 k = 1;
    if (strcmp(op, "steps") == 0) {
        if (!sk) return respond_error(id, "steps needs k");
        k = strtoll(sk, NULL, 10);
    }
    if (!boundary || !sa || !sv || !sx || k < 0) return respond_error(id, "missing field");
    int ring = strcmp(boundary, "ring") == 0;
    if (!ring && strcmp(boundary, "line") != 0) return respond_error(id, "boundary must be ring or line");
    i64 an, ad, vn, vd, count;
    if (!parse_rational(sa, &an, &ad) || !parse_rational(sv, &vn, &vd) || an <= 0 || vn <= 0)
        return respond_error(id, "a and v must be positive rationals p/q");
    i64 *pairs = read_tokens(sx, &count);
    if (!pairs) return respond_error(id, "cannot read x");
    int ok = 1;
    i64 q = lcm_checked(ad, vd, &ok);
    for (i64 i = 0; i < count; i++)
        if (pairs[2 * i] >= 0) q = lcm_checked(q, pairs[2 * i + 1], &ok);
    if (!ok || (count + k * (vn / vd + 1)) > LIMIT / q) {
        free(pairs);
        return respond_error(id, "numbers too large for 64-bit arithmetic");
    }
    Config x = {malloc((count ? count : 1) * sizeof(i64)), count};
    for (i64 i = 0; i < count; i++)
        x.vel[i] = pairs[2 * i] < 0 ? -1 : pairs[2 * i] * (q / pairs[2 * i + 1]);
    free(pairs);
    i64 a = an * (q / ad), v = vn * (q / vd);
    for (i64 t = 0; t < k; t++) {
        Config y = shift(x, q, ring);
        accelerate(y, a, v, q, ring);
        free(x.vel);
        x = y;
    }
    printf("{\"id\": \"%s\", \"result\": \"", id);
    print_config(x, q);
    printf("\"}\n");
    free(x.vel);
}

int main(void) {
    static char line[MAX_LINE];
    while (fgets(line, sizeof line, stdin)) {
        if (!parse_object(line)) {
            printf("{\"id\": null, \"error\": \"cannot parse the request\"}\n");
        } else {
            answer();
        }
        fflush(stdout);
    }
    return 0;
}
