// The vector engine of afm_score_poses, written once and compiled for each
// instruction set (score_avx2.cpp, score_avx512.cpp). The including file
// opens a namespace, sets the target with #pragma GCC target, and defines
//   Vec, kVec (floats per vector), vzero(), vset1(float), vload(const float *),
//   vfma(a, b, c) = a·b + c fused, vadd(a, b), vstore(float *, Vec).
// A block is 2·kVec poses side by side along x, each lane doing exactly the
// canonical arithmetic of afm_score_features (four fused multiply-add chains
// in feature order, then ((a0 + a1) + (a2 + a3)) + b), so every engine gives
// the same bits. Reading the voxels directly saves building 3 030 features
// per pose: the poses of a block share every voxel offset, so each feature
// is one unaligned load of consecutive floats per vector.

// A block is kVec·V poses side by side along x in each of R consecutive
// rows y. Rows share cache lines: row y + 1 reads at feature i what row y
// reads ten cube cells later, so a block of rows fetches the scene's channels
// from L2 once for all of its rows. R·V·4 accumulators must fit the
// register file (16 vector registers for AVX2, 32 for AVX-512).
template <int R, int V> struct Acc {
    Vec a[R][V][4];
};

template <int R, int V, int K>
__attribute__((always_inline)) inline void add(Acc<R, V> &acc, float w, const float *x, long row) {
    const Vec wv = vset1(w);
    // Unrolled, or GCC keeps the accumulators in memory and every
    // multiply-add waits on a store (a third of the scorer's time).
#pragma GCC unroll 4
    for (int y = 0; y < R; ++y)
#pragma GCC unroll 2
        for (int v = 0; v < V; ++v)
            acc.a[y][v][K] = vfma(wv, vload(x + y * row + v * kVec), acc.a[y][v][K]);
}

// Features I .. 4F − 1 of a group of four cube cells of F features each
// (3, or 6 with squares): feature I of the group is component I mod F of
// cell I / F, read from channel ch[I mod F] at that cell's step, into
// accumulator (O + I) mod 4. Every group starts on accumulator O, since
// 4F features are a multiple of four.
template <int R, int V, int O, int F, int I>
__attribute__((always_inline)) inline void add_group(Acc<R, V> &acc, const float *w, const float *const *ch,
                                                     const long *cs, long row) {
    if constexpr (I < 4 * F) {
        add<R, V, (O + I) % 4>(acc, w[I], ch[I % F] + cs[I / F], row);
        add_group<R, V, O, F, I + 1>(acc, w, ch, cs, row);
    }
}

// Scores the block whose first pose's torso is at voxel index base, pose
// (ix, iy) of the iterator. Requires the layout's joint features (2·15, or
// 3·15 with squares) and a cube whose cell count is a multiple of four
// (score_rows checks): then the cube's features fall on the accumulators
// in a pattern that repeats every four cells. Lanes [lane0, lane1) of each
// row are stored, as poses ix + lane.
template <int R, int V, bool SQ>
void score_block(const Row &r, long base, int ix, int iz, int lane0, int lane1) {
    static_assert(V * kVec == 16 || (V * kVec == 32 && R == 1), "a block without a bit in Channels::live");
    constexpr int NJ = (SQ ? 3 : 2) * AFM_JOINT_COUNT; // joint features: d, c (and d²)
    constexpr int F = SQ ? 6 : 3;                      // features per cube cell
    const afm_pose_iter &it = *r.it;
    const features::PoseKernel &k = it.kernels[r.t];
    const Channels &ch = *r.ch;
    const float *w = r.w;
    const long *js = k.joint_steps.data();
    const long row = it.scene->info.nx;
    Acc<R, V> acc;
    for (int y = 0; y < R; ++y)
        for (int v = 0; v < V; ++v)
            for (int a = 0; a < 4; ++a)
                acc.a[y][v][a] = vzero();
    // The joint features in layout order; feature i goes to accumulator i mod 4.
    const float *src[NJ];
    for (int j = 0; j < AFM_JOINT_COUNT; ++j) {
        src[j] = ch.dt + base + js[j];
        src[AFM_JOINT_COUNT + j] = ch.oc.get() + base + js[j];
        if constexpr (SQ)
            src[2 * AFM_JOINT_COUNT + j] = ch.d2.get() + base + js[j];
    }
    int i = 0;
    for (; i + 4 <= NJ; i += 4) {
        add<R, V, 0>(acc, w[i], src[i], row);
        add<R, V, 1>(acc, w[i + 1], src[i + 1], row);
        add<R, V, 2>(acc, w[i + 2], src[i + 2], row);
        add<R, V, 3>(acc, w[i + 3], src[i + 3], row);
    }
    if constexpr (NJ % 4 > 0)
        add<R, V, 0>(acc, w[i], src[i], row);
    if constexpr (NJ % 4 > 1)
        add<R, V, 1>(acc, w[i + 1], src[i + 1], row);
    if constexpr (NJ % 4 > 2)
        add<R, V, 2>(acc, w[i + 2], src[i + 2], row);

    // The cube, four cells at a time. A group of four whose patches of
    // voxels all have zero normals would add w · 0 to every accumulator
    // (the squares of zero are zero too), which changes no accumulator that
    // is not itself zero, and none of them is -0 (they start at +0, and
    // +0 + (±0) is +0) short of an underflow: it is skipped, in feature
    // order, so every remaining chain is unchanged.
    const float *cube[6] = {r.rx + base, r.ry + base, ch.nz.get() + base, nullptr, nullptr, nullptr};
    if constexpr (SQ) {
        cube[3] = r.rx2 + base;
        cube[4] = r.ry2 + base;
        cube[5] = ch.nz2.get() + base;
    }
    const uint8_t *live = ch.live.get() + base;
    constexpr uint8_t bit = static_cast<uint8_t>(1u << patch_bit(V * kVec, R));
    const long *cs = k.cell_steps.data();
    const size_t cells = k.cell_steps.size();
    uint16_t groups[kMaxCells / 4];
    size_t n_groups = 0;
    for (size_t q = 0; q < cells; q += 4) {
        groups[n_groups] = static_cast<uint16_t>(q / 4);
        n_groups += ((live[cs[q]] | live[cs[q + 1]] | live[cs[q + 2]] | live[cs[q + 3]]) & bit) != 0;
    }
    if (r.macs)
        *r.macs += static_cast<uint64_t>(NJ + 4 * F * n_groups) * (R * V * kVec);
    for (size_t g = 0; g < n_groups; ++g) {
        const size_t q = 4 * static_cast<size_t>(groups[g]);
        add_group<R, V, NJ % 4, F, 0>(acc, w + NJ + F * q, cube, cs + q, row);
    }

    alignas(64) float lanes[V * kVec];
    const Vec b = vset1(r.b);
    for (int y = 0; y < R; ++y) {
        for (int v = 0; v < V; ++v)
            vstore(lanes + kVec * v, vadd(vadd(vadd(acc.a[y][v][0], acc.a[y][v][1]),
                                               vadd(acc.a[y][v][2], acc.a[y][v][3])),
                                          b));
        for (int lane = lane0; lane < lane1; ++lane)
            r.out[pose_index(it, ix + lane, r.iy + y, iz, r.t)] = lanes[lane];
    }
}

// Rows r.iy … r.iy + R − 1 of heading r.t.
template <int R, int V> void score_rows(const Row &r) {
    constexpr int kLanes = V * kVec;
    const afm_pose_iter &it = *r.it;
    const afm_scene &s = *it.scene;
    const features::PoseKernel &k = it.kernels[r.t];
    const int n[3] = {s.info.nx, s.info.ny, s.info.nz};
    auto each_row = [&](auto &&fn) {
        for (int y = 0; y < R; ++y) {
            Row one = r;
            one.iy = r.iy + y;
            fn(one);
        }
    };
    if (it.layout.n_joints != AFM_JOINT_COUNT || k.cell_steps.size() % 4 != 0) {
        each_row([](const Row &one) { score_row_portable(one); }); // a layout the vector path was not written for
        return;
    }
    std::vector<float> scratch;
    const int ty = it.first[1] + r.iy;
    const bool y_inside = ty + k.lo[1] >= 0 && ty + R - 1 + k.hi[1] < n[1];
    for (int iz = 0; iz < it.dims[2]; ++iz) {
        const int tz = it.z_cells[iz];
        const bool yz_inside = y_inside && tz + k.lo[2] >= 0 && tz + k.hi[2] < n[2];
        // Blocks of voxels side by side take the vector path when every
        // kernel of the block stays on the grid. A block may start before
        // the span [x0, x1) or end after it (a span narrower than a block,
        // or its last block shifted back inside the grid): it then computes
        // poses outside the span and stores only the span's own. Poses
        // whose kernels leave the grid go through the features.
        const int x_min = -k.lo[0], x_max = n[0] - 1 - k.hi[0] - (kLanes - 1); // allowed block starts
        for (int ix = r.x0; ix < r.x1;) {
            const int want = it.first[0] + ix;
            const int tx = std::min(want, x_max);
            if (yz_inside && tx >= x_min && tx + kLanes > want) {
                const int end = std::min(r.x1, tx - it.first[0] + kLanes);
                const long base = static_cast<long>(s.index(tx, ty, tz));
                const int lane0 = ix - (tx - it.first[0]), lane1 = end - (tx - it.first[0]);
                if (it.layout.squares)
                    score_block<R, V, true>(r, base, tx - it.first[0], iz, lane0, lane1);
                else
                    score_block<R, V, false>(r, base, tx - it.first[0], iz, lane0, lane1);
                ix = end;
            } else {
                each_row([&](const Row &one) { score_one(one, ix, iz, scratch); });
                ++ix;
            }
        }
    }
}
