/*
 * rng.c - GSL mt19937 with explicit state, and seed derivation.
 */
#include "bonepose/rng.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

struct bp_rng {
	gsl_rng *g;
};

struct bp_rng *bp_rng_new(unsigned long seed)
{
	struct bp_rng *r = malloc(sizeof *r);
	if (!r)
		return NULL;
	/* Never gsl_rng_env_setup(): GSL_RNG_TYPE and GSL_RNG_SEED must not
	 * change results behind the user's back. */
	r->g = gsl_rng_alloc(gsl_rng_mt19937);
	if (!r->g) {
		free(r);
		return NULL;
	}
	gsl_rng_set(r->g, seed);
	return r;
}

void bp_rng_free(struct bp_rng *r)
{
	if (!r)
		return;
	gsl_rng_free(r->g);
	free(r);
}

void bp_rng_reseed(struct bp_rng *r, unsigned long seed)
{
	gsl_rng_set(r->g, seed);
}

double bp_rng_gauss(struct bp_rng *r, double sd)
{
	return gsl_ran_gaussian_ziggurat(r->g, sd);
}

double bp_rng_uniform(struct bp_rng *r)
{
	return gsl_rng_uniform(r->g);
}

uint64_t bp_mix64(uint64_t x)
{
	x += 0x9e3779b97f4a7c15ULL;
	x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
	x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
	return x ^ (x >> 31);
}

unsigned long bp_seed_derive(uint64_t seed, const char *salt, uint64_t k)
{
	uint64_t h = 0xcbf29ce484222325ULL;     /* FNV-1a of the salt */
	const unsigned char *p = (const unsigned char *)salt;
	unsigned long s;
	while (p && *p) {
		h ^= *p++;
		h *= 0x100000001b3ULL;
	}
	h = bp_mix64(h ^ bp_mix64(seed));
	h = bp_mix64(h ^ bp_mix64(k + 0x632be59bd9b4e019ULL));
	s = (unsigned long)(h & 0xffffffffULL);
	/* mt19937 treats seed 0 as its default seed 4357: avoid the alias. */
	return s ? s : 1;
}

uint64_t bp_seed_auto(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_REALTIME, &ts);
	return bp_mix64(((uint64_t)ts.tv_sec << 30) ^ (uint64_t)ts.tv_nsec ^
	                ((uint64_t)getpid() << 17)) % 1000000000ULL;
}
