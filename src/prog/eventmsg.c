/*
 * eventmsg.c - the events of a table named in messages (program-support
 * tier: see bpprog.h), so that a program that misses an event kind says
 * which kinds the stream has.
 */
#include "bpprog.h"
#include "events.h"
#include "bonepose/strv.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

char *bp_events_present_or_die(const struct bp_events *e)
{
	struct bp_events s;
	struct bp_strv w = BP_STRV_INIT;
	size_t i = 0, j;
	char *txt;
	bp_events_init(&s);
	for (j = 0; j < e->n; j++)
		bp_nomem_or_die(bp_events_add(&s, e->v[j].side, e->v[j].label,
		                              e->v[j].time));
	bp_events_sort(&s);
	while (i < s.n) {
		char item[BP_EVENT_SIDE_MAX + BP_EVENT_LABEL_MAX + 32];
		for (j = i; j < s.n && strcmp(s.v[j].side, s.v[i].side) == 0 &&
		            strcmp(s.v[j].label, s.v[i].label) == 0;
		     j++)
			;
		snprintf(item, sizeof item, "%s.%s (%zu)", s.v[i].side,
		         s.v[i].label, j - i);
		bp_nomem_or_die(bp_strv_push(&w, item));
		i = j;
	}
	txt = w.n ? bp_strv_join(&w, ", ") : strdup("no events");
	if (!txt)
		bp_fatal_nomem();
	bp_strv_free(&w);
	bp_events_free(&s);
	return txt;
}
