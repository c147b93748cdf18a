#pragma once
// Internal (not installed): union-find over 0..N-1 and the groups of its forest, shared by the
// perturbation analysis (clusters of states) and the first-order pole model (Ritz groups).
#include <algorithm>
#include <vector>

namespace beamequip::detail {

// union-find (the twin's _find, _union)
inline int find_root(std::vector<int>& parent, int a) {
    while (parent[a] != a) {
        parent[a] = parent[parent[a]];
        a = parent[a];
    }
    return a;
}

// The root of a set is always its smallest state.
inline void unite(std::vector<int>& parent, int a, int b) {
    const int ra = find_root(parent, a);
    const int rb = find_root(parent, b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
}

// The groups of a union-find forest, each ascending, ordered by their smallest member
// (the reference's sorted(roots.values()) / dict in insertion order), in flat form: group c
// is members[start[c] .. start[c + 1]). The buffers are reused across calls.
struct Groups {
    std::vector<int> members, start, slot, root;
    int count() const { return static_cast<int>(start.size()) - 1; }
    const int* of(int c) const { return members.data() + start[c]; }
    int size_of(int c) const { return start[c + 1] - start[c]; }
};

inline void groups_of(std::vector<int>& parent, Groups& out) {
    const int N = static_cast<int>(parent.size());
    out.slot.assign(N, -1);  // slot[root]: the group index of a root
    out.root.resize(N);
    out.members.resize(N);
    out.start.assign(N + 1, 0);  // group sizes, then their offsets
    int nc = 0;
    for (int p = 0; p < N; ++p) {
        const int r = find_root(parent, p);
        out.root[p] = r;
        if (out.slot[r] < 0) out.slot[r] = nc++;
        ++out.start[out.slot[r] + 1];
    }
    out.start.resize(nc + 1);
    for (int c = 0; c < nc; ++c) out.start[c + 1] += out.start[c];
    // fill in ascending p, so each group is ascending; root[] becomes p's fill position
    for (int p = 0; p < N; ++p) out.root[p] = out.slot[out.root[p]];
    out.slot.assign(out.start.begin(), out.start.end() - 1);  // next free place per group
    for (int p = 0; p < N; ++p) out.members[out.slot[out.root[p]]++] = p;
}

}  // namespace beamequip::detail
