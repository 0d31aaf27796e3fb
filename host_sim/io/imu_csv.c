/* IMU recording importer; see imu_csv.h for the format and the messages. */
#include "imu_csv.h"
#include "errmsg.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define IMU_CSV_G0 9.80665
#define IMU_CSV_DEG2RAD (3.14159265358979323846 / 180.0)

static const char *const key_names[IMU_CSV_NCOL] = {"t",  "ax", "ay", "az",
                                                    "wx", "wy", "wz"};

/* Line error "FILE:LINE: message"; also stops the reader. */
static int line_err(imu_csv_t *r, char *err, size_t errlen, const char *fmt,
                    ...)
{
    char where[sizeof r->name + 24];
    va_list ap;

    snprintf(where, sizeof where, "%s:%ld", r->name, r->line);
    va_start(ap, fmt);
    errmsg_vprefix(err, errlen, where, fmt, ap);
    va_end(ap);
    r->state = 2;
    return -1;
}

static int is_blank(char c) { return c == ' ' || c == '\t'; }

/* Trim spaces and tabs in place on [*b, *e). */
static void trim(const char **b, const char **e)
{
    while (*b < *e && is_blank(**b)) {
        (*b)++;
    }
    while (*e > *b && is_blank((*e)[-1])) {
        (*e)--;
    }
}

/* Does [b, e) equal s after trimming both? */
static int name_eq(const char *b, const char *e, const char *s)
{
    const char *se = s + strlen(s);
    size_t n;

    trim(&b, &e);
    trim(&s, &se);
    n = (size_t)(e - b);
    return n == (size_t)(se - s) && memcmp(b, s, n) == 0;
}

/*
 * Read one line into r->buf without its newline and trailing \r; r->line
 * counts it. Returns 1 line read, 0 end of file before any byte, -1 error.
 * getc rather than fgets so that NUL bytes and over-long lines are seen.
 */
static int read_line(imu_csv_t *r, char *err, size_t errlen)
{
    size_t n = 0;
    int c;

    for (;;) {
        c = getc(r->fp);
        if (c == EOF || c == '\n') {
            break;
        }
        if (c == '\0') {
            r->line++;
            return line_err(r, err, errlen, "NUL byte in line");
        }
        if (n >= IMU_CSV_LINE_MAX - 1) {
            r->line++;
            return line_err(r, err, errlen, "line longer than %d bytes",
                            IMU_CSV_LINE_MAX - 1);
        }
        r->buf[n++] = (char)c;
    }
    if (c == EOF && ferror(r->fp)) {
        int e = errno;
        r->line++;
        return line_err(r, err, errlen, "read error: %s", strerror(e));
    }
    if (c == EOF && n == 0) {
        return 0;
    }
    r->line++;
    if (n > 0 && r->buf[n - 1] == '\r') {
        n--;
    }
    r->buf[n] = '\0';
    return 1;
}

static int is_empty_line(const char *s)
{
    while (is_blank(*s)) {
        s++;
    }
    return *s == '\0';
}

static int check_opts(const imu_csv_opts_t *o, char *msg, size_t msglen)
{
    int seen[3] = {0, 0, 0};
    int i, j;

    if (!(isfinite(o->time_scale) && o->time_scale > 0.0)) {
        errmsg_set(msg, msglen, "time_scale must be finite and > 0, not %g",
                o->time_scale);
        return -1;
    }
    if (!(isfinite(o->acc_scale) && o->acc_scale != 0.0)) {
        errmsg_set(msg, msglen, "acc_scale must be finite and non-zero");
        return -1;
    }
    if (!(isfinite(o->gyro_scale) && o->gyro_scale != 0.0)) {
        errmsg_set(msg, msglen, "gyro_scale must be finite and non-zero");
        return -1;
    }
    for (i = 0; i < 3; i++) {
        int s = o->remap_src[i];
        if (s < 0 || s > 2 || seen[s]) {
            errmsg_set(msg, msglen, "remap_src must be a permutation of 0,1,2");
            return -1;
        }
        seen[s] = 1;
        if (o->remap_sign[i] != 1 && o->remap_sign[i] != -1) {
            errmsg_set(msg, msglen, "remap_sign must be +1 or -1");
            return -1;
        }
    }
    for (i = 0; i < IMU_CSV_NCOL; i++) {
        const char *b = o->col[i], *e;
        if (b == NULL) {
            errmsg_set(msg, msglen, "no column name for %s", key_names[i]);
            return -1;
        }
        e = b + strlen(b);
        trim(&b, &e);
        if (b == e) {
            errmsg_set(msg, msglen, "empty column name for %s", key_names[i]);
            return -1;
        }
        for (j = 0; j < i; j++) {
            if (name_eq(b, e, o->col[j])) {
                errmsg_set(msg, msglen, "%s and %s both use column \"%.*s\"",
                        key_names[j], key_names[i], (int)(e - b), b);
                return -1;
            }
        }
    }
    return 0;
}

void imu_csv_opts_default(imu_csv_opts_t *o)
{
    int i;

    for (i = 0; i < IMU_CSV_NCOL; i++) {
        o->col[i] = key_names[i];
    }
    o->time_scale = 1.0;
    o->acc_scale = 1.0;
    o->gyro_scale = 1.0;
    for (i = 0; i < 3; i++) {
        o->remap_src[i] = i;
        o->remap_sign[i] = 1;
    }
    o->sensors = IMU_CSV_ACC | IMU_CSV_GYRO;
    o->allow_unordered = 0;
}

/* Is column k wanted under the sensor mask? (t always is.) */
static int col_wanted(unsigned sensors, int k)
{
    return k == 0 || (k <= 3 ? (sensors & IMU_CSV_ACC) != 0 : (sensors & IMU_CSV_GYRO) != 0);
}

/* Parse "x=-y,y=z,z=x" into src/sign; 0 or -1 with a message. */
static int parse_remap(const char *v, int src[3], int sign[3], char *err,
                       size_t errlen)
{
    int lhs_seen[3] = {0, 0, 0}, rhs_seen[3] = {0, 0, 0};
    const char *p = v;
    int items = 0;
    int i;

    for (;;) {
        int h, s = 1, a;

        while (is_blank(*p)) {
            p++;
        }
        if (*p < 'x' || *p > 'z') {
            errmsg_set(err, errlen,
                    "axis-remap: expected x, y or z at \"%s\" in \"%s\" "
                    "(form: x=-y,y=z,z=x)",
                    p, v);
            return -1;
        }
        h = *p++ - 'x';
        while (is_blank(*p)) {
            p++;
        }
        if (*p != '=') {
            errmsg_set(err, errlen, "axis-remap: expected '=' after %c in \"%s\"",
                    'x' + h, v);
            return -1;
        }
        p++;
        while (is_blank(*p)) {
            p++;
        }
        if (*p == '+' || *p == '-') {
            s = *p++ == '-' ? -1 : 1;
        }
        if (*p < 'x' || *p > 'z') {
            errmsg_set(err, errlen,
                    "axis-remap: expected raw axis x, y or z after %c= in "
                    "\"%s\"",
                    'x' + h, v);
            return -1;
        }
        a = *p++ - 'x';
        if (lhs_seen[h]) {
            errmsg_set(err, errlen,
                    "axis-remap: head axis %c given twice in \"%s\"", 'x' + h,
                    v);
            return -1;
        }
        if (rhs_seen[a]) {
            errmsg_set(err, errlen, "axis-remap: raw axis %c used twice in \"%s\"",
                    'x' + a, v);
            return -1;
        }
        lhs_seen[h] = rhs_seen[a] = 1;
        src[h] = a;
        sign[h] = s;
        items++;
        while (is_blank(*p)) {
            p++;
        }
        if (*p == '\0') {
            break;
        }
        if (*p != ',' || items == 3) {
            errmsg_set(err, errlen, "axis-remap: unexpected \"%s\" in \"%s\"", p,
                    v);
            return -1;
        }
        p++;
    }
    for (i = 0; i < 3; i++) {
        if (!lhs_seen[i]) {
            errmsg_set(err, errlen, "axis-remap: head axis %c missing in \"%s\"",
                    'x' + i, v);
            return -1;
        }
    }
    return 0;
}

int imu_csv_opt(imu_csv_opts_t *o, const char *name, const char *value,
                char *err, size_t errlen)
{
    if (name == NULL) {
        errmsg_set(err, errlen, "option name missing");
        return -1;
    }
    if (value == NULL) {
        errmsg_set(err, errlen, "%s: needs a value", name);
        return -1;
    }
    if (strcmp(name, "imu-col") == 0) {
        const char *eq = strchr(value, '=');
        const char *kb = value, *ke, *nb, *ne;
        int k;

        if (eq == NULL) {
            errmsg_set(err, errlen, "imu-col: expected KEY=NAME, got \"%s\"",
                    value);
            return -1;
        }
        ke = eq;
        trim(&kb, &ke);
        for (k = 0; k < IMU_CSV_NCOL; k++) {
            if (name_eq(kb, ke, key_names[k])) {
                break;
            }
        }
        if (k == IMU_CSV_NCOL) {
            errmsg_set(err, errlen,
                    "imu-col: unknown key \"%.*s\" (want t,ax,ay,az,wx,wy,wz)",
                    (int)(ke - kb), kb);
            return -1;
        }
        nb = eq + 1;
        ne = nb + strlen(nb);
        trim(&nb, &ne);
        if (nb == ne) {
            errmsg_set(err, errlen, "imu-col: empty column name for %s",
                    key_names[k]);
            return -1;
        }
        o->col[k] = nb; /* trailing blanks are ignored when matching */
        return 0;
    }
    if (strcmp(name, "time-unit") == 0) {
        double s;
        if (strcmp(value, "s") == 0) {
            s = 1.0;
        } else if (strcmp(value, "ms") == 0) {
            s = 1e-3;
        } else if (strcmp(value, "us") == 0) {
            s = 1e-6;
        } else {
            errmsg_set(err, errlen,
                    "time-unit: unknown unit \"%s\" (want s, ms, us)", value);
            return -1;
        }
        o->time_scale = s;
        return 0;
    }
    if (strcmp(name, "acc-unit") == 0) {
        double s;
        if (strcmp(value, "mps2") == 0) {
            s = 1.0;
        } else if (strcmp(value, "g") == 0) {
            s = IMU_CSV_G0;
        } else {
            errmsg_set(err, errlen, "acc-unit: unknown unit \"%s\" (want mps2, g)",
                    value);
            return -1;
        }
        o->acc_scale = s;
        return 0;
    }
    if (strcmp(name, "gyro-unit") == 0) {
        double s;
        if (strcmp(value, "rads") == 0) {
            s = 1.0;
        } else if (strcmp(value, "dps") == 0) {
            s = IMU_CSV_DEG2RAD;
        } else {
            errmsg_set(err, errlen,
                    "gyro-unit: unknown unit \"%s\" (want rads, dps)", value);
            return -1;
        }
        o->gyro_scale = s;
        return 0;
    }
    if (strcmp(name, "axis-remap") == 0) {
        int src[3], sign[3], i;
        if (parse_remap(value, src, sign, err, errlen) != 0) {
            return -1;
        }
        for (i = 0; i < 3; i++) {
            o->remap_src[i] = src[i];
            o->remap_sign[i] = sign[i];
        }
        return 0;
    }
    errmsg_set(err, errlen,
            "unknown option \"%s\" (want imu-col, time-unit, acc-unit, "
            "gyro-unit, axis-remap)",
            name);
    return -1;
}

/* Match the header in r->buf against o->col; fills r->idx, r->nfields. */
static int parse_header(imu_csv_t *r, const imu_csv_opts_t *o, char *err,
                        size_t errlen)
{
    const char *p = r->buf;
    int field = 0;
    int k;

    /* UTF-8 byte order mark, as written by some spreadsheet exports. */
    if (memcmp(p, "\xEF\xBB\xBF", 3) == 0) {
        p += 3;
    }
    for (k = 0; k < IMU_CSV_NCOL; k++) {
        r->idx[k] = -1;
    }
    for (;;) {
        const char *e = strchr(p, ',');
        if (e == NULL) {
            e = p + strlen(p);
        }
        for (k = 0; k < IMU_CSV_NCOL; k++) {
            if (!name_eq(p, e, o->col[k])) {
                continue;
            }
            if (r->idx[k] >= 0) {
                const char *b = p, *te = e;
                trim(&b, &te);
                return line_err(r, err, errlen,
                                "duplicate column \"%.*s\" (fields %d and %d)",
                                (int)(te - b), b, r->idx[k] + 1, field + 1);
            }
            r->idx[k] = field;
        }
        field++;
        if (*e == '\0') {
            break;
        }
        p = e + 1;
    }
    r->nfields = field;
    for (k = 0; k < IMU_CSV_NCOL; k++) {
        if (!col_wanted(o->sensors, k)) {
            r->idx[k] = -1; /* not read, even when present */
        } else if (r->idx[k] < 0) {
            const char *b = o->col[k], *e = b + strlen(b);
            trim(&b, &e);
            return line_err(r, err, errlen, "missing column \"%.*s\" (for %s)",
                            (int)(e - b), b, key_names[k]);
        }
    }
    return 0;
}

int imu_csv_open(imu_csv_t *r, const char *path, const imu_csv_opts_t *o,
                 char *err, size_t errlen)
{
    char msg[256];
    int rc, i;

    r->fp = NULL;
    r->own_fp = 0;
    r->state = 2;
    r->line = 0;
    r->nfields = 0;
    r->have_prev = 0;
    r->t_prev = 0.0;
    r->t_prev_raw = 0.0;
    r->buf[0] = '\0';
    snprintf(r->name, sizeof r->name, "%s",
             strcmp(path, "-") == 0 ? "<stdin>" : path);

    if (check_opts(o, msg, sizeof msg) != 0) {
        errmsg_set(err, errlen, "%s: invalid options: %s", r->name, msg);
        return -1;
    }
    if ((o->sensors & (IMU_CSV_ACC | IMU_CSV_GYRO)) == 0 ||
        (o->sensors & ~(IMU_CSV_ACC | IMU_CSV_GYRO)) != 0) {
        errmsg_set(err, errlen, "%s: invalid options: sensors must be acc, gyro or both",
                   r->name);
        return -1;
    }
    r->allow_unordered = o->allow_unordered != 0;
    r->time_scale = o->time_scale;
    r->acc_scale = o->acc_scale;
    r->gyro_scale = o->gyro_scale;
    for (i = 0; i < 3; i++) {
        r->remap_src[i] = o->remap_src[i];
        r->remap_sign[i] = o->remap_sign[i];
    }

    if (strcmp(path, "-") == 0) {
        r->fp = stdin;
    } else {
        r->fp = fopen(path, "r");
        if (r->fp == NULL) {
            errmsg_set(err, errlen, "%s: cannot open: %s", r->name,
                    strerror(errno));
            return -1;
        }
        r->own_fp = 1;
    }
    r->state = 0;
    rc = read_line(r, err, errlen);
    if (rc == 0) {
        r->line = 1;
        rc = line_err(r, err, errlen, "empty file (no header line)");
    } else if (rc == 1 && is_empty_line(r->buf)) {
        rc = line_err(r, err, errlen, "empty header line");
    } else if (rc == 1) {
        rc = parse_header(r, o, err, errlen);
    }
    if (rc < 0) {
        imu_csv_close(r);
        return -1;
    }
    return 0;
}

/* Parse the trimmed field [b, e) as a finite number. */
static int parse_num(imu_csv_t *r, int k, char *b, char *e, double *out,
                     char *err, size_t errlen)
{
    char *end;
    double v;

    while (b < e && is_blank(*b)) {
        b++;
    }
    while (e > b && is_blank(e[-1])) {
        e--;
    }
    if (b == e) {
        return line_err(r, err, errlen, "field %d (%s) is empty", r->idx[k] + 1,
                        key_names[k]);
    }
    *e = '\0'; /* r->buf is ours; the field ends at a ',' or the NUL */
    v = strtod(b, &end);
    if (end == b || *end != '\0') {
        return line_err(r, err, errlen,
                        "field %d (%s) is not a number: \"%.40s\"",
                        r->idx[k] + 1, key_names[k], b);
    }
    if (!isfinite(v)) {
        return line_err(r, err, errlen,
                        "field %d (%s) is not finite: \"%.40s\"", r->idx[k] + 1,
                        key_names[k], b);
    }
    *out = v;
    return 0;
}

int imu_csv_next(imu_csv_t *r, imu_csv_row_t *row, char *err, size_t errlen)
{
    char *fb[IMU_CSV_NCOL], *fe[IMU_CSV_NCOL];
    double raw[IMU_CSV_NCOL], acc[3], gyr[3], t;
    char *p;
    int field, k, i, rc;

    if (r->state == 1) {
        return 0;
    }
    if (r->state != 0 || r->fp == NULL) {
        errmsg_set(err, errlen, "%s:%ld: reader stopped after an earlier error",
                r->name, r->line);
        return -1;
    }
    rc = read_line(r, err, errlen);
    if (rc <= 0) {
        if (rc == 0) {
            r->state = 1;
        }
        return rc;
    }
    if (is_empty_line(r->buf)) {
        return line_err(r, err, errlen, "empty line");
    }

    /* Split in place; remember where the wanted fields are. */
    for (k = 0; k < IMU_CSV_NCOL; k++) {
        fb[k] = fe[k] = NULL;
    }
    p = r->buf;
    field = 0;
    for (;;) {
        char *e = strchr(p, ',');
        if (e == NULL) {
            e = p + strlen(p);
        }
        for (k = 0; k < IMU_CSV_NCOL; k++) {
            if (r->idx[k] == field) {
                fb[k] = p;
                fe[k] = e;
            }
        }
        field++;
        if (*e == '\0') {
            break;
        }
        p = e + 1;
    }
    if (field != r->nfields) {
        return line_err(r, err, errlen, "expected %d fields, got %d",
                        r->nfields, field);
    }
    for (k = 0; k < IMU_CSV_NCOL; k++) {
        raw[k] = 0.0;
        if (r->idx[k] >= 0 && parse_num(r, k, fb[k], fe[k], &raw[k], err, errlen) != 0) {
            return -1;
        }
    }

    t = raw[0] * r->time_scale;
    for (i = 0; i < 3; i++) {
        acc[i] = raw[1 + i] * r->acc_scale;
        gyr[i] = raw[4 + i] * r->gyro_scale;
    }
    for (i = 0; i < 3; i++) {
        if (!isfinite(t) || !isfinite(acc[i]) || !isfinite(gyr[i])) {
            return line_err(r, err, errlen,
                            "value out of range after unit scaling");
        }
    }
    if (r->have_prev && !(t > r->t_prev) && !r->allow_unordered) {
        return line_err(r, err, errlen, "time not increasing: %f after %f",
                        raw[0], r->t_prev_raw);
    }
    r->have_prev = 1;
    r->t_prev = t;
    r->t_prev_raw = raw[0];

    row->t = t;
    for (i = 0; i < 3; i++) {
        row->f[i] = r->remap_sign[i] * acc[r->remap_src[i]];
        row->w[i] = r->remap_sign[i] * gyr[r->remap_src[i]];
    }
    return 1;
}

long imu_csv_line(const imu_csv_t *r) { return r->line; }

void imu_csv_close(imu_csv_t *r)
{
    if (r->fp != NULL && r->own_fp) {
        fclose(r->fp);
    }
    r->fp = NULL;
    r->own_fp = 0;
    if (r->state == 0) {
        r->state = 1;
    }
}
