// The one key search of the samplers (anim_sample.glsl's tracks, anim_grid.glsl's shared key
// times, anim_weights.comp's weight tracks): the largest k with times[first + k] ≤ t, for
// times[first] < t < times[first + count − 1]. The including shader defines anim_time(i).
#ifndef QUATVK_ANIM_SEARCH_GLSL
#define QUATVK_ANIM_SEARCH_GLSL

uint anim_search_key(uint first, uint count, float t) {
    uint lo = 0u, hi = count - 1u;  // times[lo] ≤ t < times[hi]
    while (hi - lo > 1u) {
        uint mid = (lo + hi) >> 1;
        if (anim_time(first + mid) <= t) lo = mid; else hi = mid;
    }
    return lo;
}

#endif
