/*
 * events.h - the events of a trial (foot strikes, foot offs, any labelled
 * instant) and how a stream carries them in its metadata.
 *
 * An event has a side (the C3D "context": left, right, general), a label
 * (foot-strike, foot-off, ...) and a time.  A table carries its events as
 * one metadata line per side and label, the times in increasing order:
 *
 *     # events.right.foot-strike: 0.1405 1.22
 *     # events.left.foot-off: 0.29 1.372
 *
 * Times are in seconds on the table's own time axis (the 'time' column),
 * so that an event at time t falls at the fractional row index
 * (t - time of row 0) rate of a uniformly sampled table.  Sides and labels
 * are "slugs": lower case letters, digits, '-' and '_' only ("Foot
 * Strike" becomes foot-strike, so C3D labels map onto keys).  Events
 * outside the table's time range may be listed: they are facts about the
 * recording; whoever cuts cycles uses those within it.
 * Nothing here prints or exits; functions that can run out of memory
 * return BP_ENOMEM and leave their output as it was.
 */
#ifndef BONEPOSE_EVENTS_H
#define BONEPOSE_EVENTS_H

#include <stddef.h>

#include "bonepose/error.h"
#include "bonepose/meta.h"

/* Room for a side and a label with its terminator: a C3D label or context
 * (a row of a character parameter, at most 255 bytes) fits whole; a
 * longer one is refused, never cut. */
#define BP_EVENT_SIDE_MAX 256
#define BP_EVENT_LABEL_MAX 256

/* The metadata key prefix of event lines. */
#define BP_EVENTS_PREFIX "events."

struct bp_event {
	char side[BP_EVENT_SIDE_MAX];   /* slug: "left", "right", "general" */
	char label[BP_EVENT_LABEL_MAX]; /* slug: "foot-strike", "foot-off" */
	double time;                    /* s, on the table's time axis */
};

struct bp_events {
	size_t n, cap;
	struct bp_event *v;  /* v[0..n-1] */
};

void bp_events_init(struct bp_events *e);
void bp_events_free(struct bp_events *e);

/*
 * The slug of src into dst (size n >= 2): ASCII letters lowered, digits,
 * '-' and '_' kept, every other run of characters (spaces, '.', ':')
 * becomes one '-', none at either end ("Foot Strike" -> "foot-strike",
 * " Left " -> "left").  Returns its length; 0 when nothing is left (an
 * empty or all-punctuation src), and the slug is cut to n - 1 bytes.
 */
size_t bp_event_slug(char *dst, size_t n, const char *src);
/* The length of src's whole slug, however long (so that a caller can
 * refuse one that its buffer would cut). */
size_t bp_event_slug_len(const char *src);

/* Append the event (side, label) at time t (s), side and label slugged.
 * BP_OK; BP_EINVAL (nothing appended) for a non-finite t or a side or
 * label whose slug is empty; BP_ERANGE for one whose slug is longer than
 * BP_EVENT_SIDE_MAX - 1 or BP_EVENT_LABEL_MAX - 1 (never cut); BP_ENOMEM. */
int bp_events_add(struct bp_events *e, const char *side, const char *label,
                  double t);
/* bp_events_add(), unless e holds an event of that side and label within
 * tol s of t: then nothing is appended and *added is 0 (1 otherwise). */
int bp_events_add_unique(struct bp_events *e, const char *side,
                         const char *label, double t, double tol,
                         int *added);

/*
 * The usual labels of laboratories' events as a side and a kind, so that
 * every program finds a foot strike as events.SIDE.foot-strike: Vicon's
 * context and label ("Right", "Foot Strike"), and the labels that carry
 * the side themselves, without a context, as Qualisys and others export
 * them and a C3D header's event block holds them (RHS, LTO, "Right Foot
 * Strike").  A label is compared by its letters and digits alone, case
 * ignored ("Right_Foot-Strike" is "Right Foot Strike").  Built in:
 *
 *   foot-strike   foot strike, heel strike, foot contact, heel contact,
 *                 initial contact; HS, FS, HC, IC, FC
 *   foot-off      foot off, toe off; FO, TO
 *
 * with the side before the kind (Right, Left, R or L: "Left Foot Off",
 * RHS, LTO) or after it (Right or Left; R or L after a blank, '_' or '-':
 * "HS_R"), or, without a side in the label, the context's (Right or Left),
 * else general.  Any other label stays what it was: its context's side
 * (general without one) and its slug (STRT becomes general.strt).
 */
struct bp_event_rule {
	char *label;   /* letters and digits of the label, lower case */
	char *side;    /* a slug, or NULL: the context's side */
	char *kind;    /* a slug */
};
struct bp_event_map {
	size_t n, cap;
	struct bp_event_rule *v;   /* the user's rules, tried first */
	int builtin;               /* 1: then the built-in rules (default) */
};

void bp_event_map_init(struct bp_event_map *m);
void bp_event_map_free(struct bp_event_map *m);
/*
 * Add the rules of spec, "LABEL=SIDE.KIND,...": the events labelled LABEL
 * (compared as above) become events.SIDE.KIND; "LABEL=KIND" keeps the
 * context's side (general without one); the word "none" turns the
 * built-in rules off.  A later rule for a label replaces an earlier one.
 * BP_OK; BP_EINVAL with err "--event-map: 'ITEM' ..." for an item that
 * is none of these (no '=', no letter or digit in LABEL, a SIDE or KIND
 * whose slug is empty or too long); BP_ENOMEM.
 */
int bp_event_map_parse(struct bp_event_map *m, const char *spec,
                       struct bp_error *err);

/* What bp_event_map_apply() did. */
#define BP_EVENT_KEPT 0      /* no rule: the context's side, the label */
#define BP_EVENT_BUILTIN 1   /* a built-in rule */
#define BP_EVENT_USER 2      /* one of the user's rules */
#define BP_EVENT_CONFLICT 3  /* the label names the other side than its
                                context (Left, RHS): kept as it was */

/*
 * The side and kind (slugs) of an event of context ctx (NULL or "" for
 * none) and label into side and kind, of BP_EVENT_SIDE_MAX and
 * BP_EVENT_LABEL_MAX bytes; returns one of the codes above, or -1 when
 * the context's or the label's slug is longer than those (nothing cut: the
 * caller refuses the event).  A context or label of no letters or digits
 * gives "general" and "event".
 */
int bp_event_map_apply(const struct bp_event_map *m, const char *ctx,
                       const char *label, char *side, char *kind);

/* Sort by side, then label, then time (a stable, total order). */
void bp_events_sort(struct bp_events *e);

/*
 * The times of the events of one side and label (slugs as stored), in
 * increasing order: the first cap into t (t may be NULL with cap 0);
 * returns how many there are.
 */
size_t bp_events_times(const struct bp_events *e, const char *side,
                       const char *label, double *t, size_t cap);

/*
 * Append the events of every "# events.SIDE.LABEL: T ..." line of m to e.
 * BP_OK; BP_EPARSE with err "metadata 'KEY': ..." for a key without a
 * side and a label, or a time that is not a finite number, and BP_ERANGE
 * for a side or label longer than an event's (e then holds the events of
 * the lines before); BP_ENOMEM.
 */
int bp_events_from_meta(struct bp_events *e, const struct bp_meta *m,
                        struct bp_error *err);

/* Remove every "# events.*" line of m; returns how many. */
size_t bp_events_remove_meta(struct bp_meta *m);

/*
 * Write the events of e into m, one "# events.SIDE.LABEL:" line per side
 * and label (replacing a line of that key, else appended, in the order
 * of bp_events_sort()), times in increasing order and in the stream's
 * number format (bp_num_format: at most nine decimals).  Lines of other
 * keys are left alone.  BP_OK or BP_ENOMEM.
 */
int bp_events_to_meta(const struct bp_events *e, struct bp_meta *m);

#endif
