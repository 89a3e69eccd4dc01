/*
 * rng.h - reproducible random numbers (GSL's mt19937, explicit state).
 *
 * Every random program takes --seed S.  The stream of table (trial) k is
 * seeded with bp_seed_derive(S, PROG, k), so that trial k is the same
 * whether it is computed alone or among others, and two programs given the
 * same seed draw independent numbers.  GSL seeds mt19937 with 32 bits; the
 * derivation hashes the full 64-bit seed, the salt and the trial into them.
 */
#ifndef BONEPOSE_RNG_H
#define BONEPOSE_RNG_H

#include <stdint.h>

#pragma GCC visibility push(default)

struct bp_rng;

struct bp_rng *bp_rng_new(unsigned long seed);
void bp_rng_free(struct bp_rng *r);
void bp_rng_reseed(struct bp_rng *r, unsigned long seed);
/* A normal deviate with mean 0 and standard deviation sd. */
double bp_rng_gauss(struct bp_rng *r, double sd);
/* A uniform deviate in [0, 1). */
double bp_rng_uniform(struct bp_rng *r);

/* The 32-bit generator seed of trial k of program salt under seed. */
unsigned long bp_seed_derive(uint64_t seed, const char *salt, uint64_t k);
/* A seed for runs without --seed (time and process id). */
uint64_t bp_seed_auto(void);
/* The splitmix64 step, a good 64-bit mixer. */
uint64_t bp_mix64(uint64_t x);

#pragma GCC visibility pop

#endif
