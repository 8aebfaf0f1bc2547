#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "field_test_support.h"
#include "guiding/kdtree.h"
#include "guiding/sufficient_statistics.h"

namespace guiding {
namespace {

using field_test::smallConfig;

PositionBounds box(glm::vec3 lower, glm::vec3 upper) {
    PositionBounds b;
    b.lower = lower;
    b.upper = upper;
    return b;
}

TEST(KdTreeSplitPlane, LargestVarianceAxisAtTheMean) {
    PositionStatistics statistics;
    // y has the largest spread; the mean along y is 0.7 + ... computed below.
    std::vector<glm::vec3> points = {{0.1f, 0.0f, 0.2f}, {0.2f, 3.0f, 0.1f}, {0.15f, 1.0f, 0.3f},
                                     {0.1f, 0.5f, 0.2f}};
    statistics.addBatch(points);
    const auto plane = chooseSplitPlane(statistics);
    ASSERT_TRUE(plane.has_value());
    EXPECT_EQ(plane->axis, 1);
    EXPECT_EQ(plane->position, static_cast<float>((0.0 + 3.0 + 1.0 + 0.5) / 4.0));
}

TEST(KdTreeSplitPlane, DegenerateDataIsNotSplit) {
    PositionStatistics single, identical;
    single.add(glm::vec3(1.0f));
    EXPECT_FALSE(chooseSplitPlane(single).has_value());
    identical.addBatch(std::vector<glm::vec3>(100, glm::vec3(1.0e6f, 2.0f, 3.0f)));
    EXPECT_FALSE(chooseSplitPlane(identical).has_value());
}

// At 1e6 the float spacing is 1/16: many samples at x0 and one at the next float make the mean
// round to x0, which would leave the left child empty; the plane must still separate them.
TEST(KdTreeSplitPlane, MeanRoundingToTheLowerBoundStillSeparates) {
    const float x0 = 1.0e6f;
    const float x1 = std::nextafter(x0, 2.0e6f);
    std::vector<glm::vec3> points(100000, glm::vec3(x0, 0.0f, 0.0f));
    points.push_back(glm::vec3(x1, 0.0f, 0.0f));
    PositionStatistics statistics;
    statistics.addBatch(points);
    const auto plane = chooseSplitPlane(statistics);
    ASSERT_TRUE(plane.has_value());
    EXPECT_EQ(plane->axis, 0);
    EXPECT_GT(plane->position, x0);
    EXPECT_LE(plane->position, x1);
}

TEST(KdTree, FindLeafFollowsSplitConvention) {
    KdTree tree;
    EXPECT_EQ(tree.findRegion(glm::vec3(5.0f)), 0u);
    const uint32_t left = tree.splitLeaf(0, SplitPlane{2, 1.5f}, 0, 1);
    EXPECT_EQ(left, 1u);
    EXPECT_EQ(tree.findRegion(glm::vec3(0, 0, 1.4999f)), 0u);
    EXPECT_EQ(tree.findRegion(glm::vec3(0, 0, 1.5f)), 1u);  // on the plane: right
    tree.splitLeaf(2, SplitPlane{0, -1.0f}, 1, 2);
    EXPECT_EQ(tree.findRegion(glm::vec3(-2, 0, 3)), 1u);
    EXPECT_EQ(tree.findRegion(glm::vec3(0, 0, 3)), 2u);
    EXPECT_EQ(tree.leafCount(), 3u);
    EXPECT_THROW(tree.splitLeaf(0, SplitPlane{0, 0.0f}, 3, 4), std::invalid_argument);
}

// The routing box of a region contains exactly the points findRegion sends to it: random trees
// (repeated planes on one axis, planes outside earlier ones), random points and points on every
// split plane and its neighbouring floats, points far outside; NaN points are in no box.
TEST(KdTree, RoutingBoxesContainExactlyThePointsOfTheirRegion) {
    std::mt19937 engine(3);
    std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
    for (int trial = 0; trial < 20; ++trial) {
        KdTree tree;
        uint32_t regions = 1;
        std::vector<float> planes;
        for (int split = 0; split < 40; ++split) {
            const std::vector<KdNode>& nodes = tree.nodes();
            std::vector<uint32_t> leaves;
            for (uint32_t n = 0; n < nodes.size(); ++n)
                if (nodes[n].isLeaf()) leaves.push_back(n);
            const uint32_t leaf = leaves[engine() % leaves.size()];
            const SplitPlane plane{int(engine() % 3), uniform(engine)};
            planes.push_back(plane.position);
            tree.splitLeaf(leaf, plane, nodes[leaf].payload, regions++);
        }
        const std::vector<RoutingBox> boxes = tree.regionRoutingBoxes();
        ASSERT_EQ(boxes.size(), regions);
        std::vector<glm::vec3> points;
        for (int i = 0; i < 2000; ++i)
            points.push_back(2.0f * glm::vec3(uniform(engine), uniform(engine), uniform(engine)));
        for (float plane : planes) {
            for (float value : {plane, std::nextafter(plane, -2.0f), std::nextafter(plane, 2.0f)}) {
                for (int axis = 0; axis < 3; ++axis) {
                    glm::vec3 point(uniform(engine), uniform(engine), uniform(engine));
                    point[axis] = value;
                    points.push_back(point);
                }
            }
        }
        points.push_back(glm::vec3(3e38f, -1e30f, 0.0f));
        for (const glm::vec3& point : points) {
            const uint32_t region = tree.findRegion(point);
            for (uint32_t r = 0; r < regions; ++r)
                ASSERT_EQ(boxes[r].contains(point), r == region) << trial << " region " << r;
        }
        // Non-finite points: never in the box of a leaf they are not sent to.
        const float infinity = std::numeric_limits<float>::infinity();
        for (const glm::vec3& point :
             {glm::vec3(infinity, 0.0f, 0.0f), glm::vec3(-infinity, 0.5f, -0.5f),
              glm::vec3(0.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f)}) {
            const uint32_t region = tree.findRegion(point);
            for (uint32_t r = 0; r < regions; ++r) {
                if (r != region) {
                    EXPECT_FALSE(boxes[r].contains(point)) << trial;
                }
            }
        }
    }
}

// The batched walk (8 points down together, no branch per point) lands where findRegion does:
// random trees, points on and beside every plane, non-finite points, counts that are not a
// multiple of 8.
TEST(KdTree, FindRegionsAgreesWithFindRegion) {
    std::mt19937 engine(11);
    std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
    const float infinity = std::numeric_limits<float>::infinity();
    for (int trial = 0; trial < 20; ++trial) {
        KdTree tree;
        uint32_t regions = 1;
        std::vector<float> planes;
        for (int split = 0; split < 5 * trial; ++split) {
            const std::vector<KdNode>& nodes = tree.nodes();
            std::vector<uint32_t> leaves;
            for (uint32_t n = 0; n < nodes.size(); ++n)
                if (nodes[n].isLeaf()) leaves.push_back(n);
            // Deep chains as well as bushy trees: often the most recent leaf.
            const uint32_t leaf =
                engine() % 2 ? leaves.back() : leaves[engine() % leaves.size()];
            const SplitPlane plane{int(engine() % 3), uniform(engine)};
            planes.push_back(plane.position);
            tree.splitLeaf(leaf, plane, nodes[leaf].payload, regions++);
        }
        std::vector<glm::vec3> points;
        for (int i = 0; i < 1000 + trial; ++i)
            points.push_back(2.0f * glm::vec3(uniform(engine), uniform(engine), uniform(engine)));
        for (float plane : planes) {
            for (float value : {plane, std::nextafter(plane, -2.0f), std::nextafter(plane, 2.0f)}) {
                glm::vec3 point(uniform(engine), uniform(engine), uniform(engine));
                point[engine() % 3] = value;
                points.push_back(point);
            }
        }
        points.push_back(glm::vec3(infinity, -infinity, 0.0f));
        points.push_back(glm::vec3(0.0f, std::numeric_limits<float>::quiet_NaN(), 0.5f));
        for (size_t count : {points.size(), size_t(7), size_t(8), size_t(0)}) {
            std::vector<uint32_t> found(count, ~0u);
            tree.findRegions(count, [&](size_t i) { return points[i]; }, found.data());
            for (size_t i = 0; i < count; ++i)
                ASSERT_EQ(found[i], tree.findRegion(points[i])) << trial << " point " << i;
        }
    }
}

TEST(KdTree, SetNodesRejectsMalformedTrees) {
    KdTree tree;
    std::vector<KdNode> good = {{0, 0.5f, 1}, {KdNode::kLeaf, 0, 0}, {KdNode::kLeaf, 0, 1}};
    EXPECT_NO_THROW(tree.setNodes(good, 2));
    auto bad = good;
    bad[0].payload = 0;  // child before parent
    EXPECT_THROW(tree.setNodes(bad, 2), std::invalid_argument);
    bad = good;
    bad[2].payload = 0;  // region used twice, region 1 unused
    EXPECT_THROW(tree.setNodes(bad, 2), std::invalid_argument);
    bad = good;
    bad[0].axis = 7;
    EXPECT_THROW(tree.setNodes(bad, 2), std::invalid_argument);
    EXPECT_THROW(tree.setNodes(good, 3), std::invalid_argument);  // region 2 has no leaf
    EXPECT_THROW(tree.setNodes({}, 1), std::invalid_argument);
}

// ---- Subdivision inside the field -----------------------------------------------------------

SyntheticTarget twoLobeTarget() { return makeMultiLobeTarget(2, glm::vec3(0.5f), 0.0f, 3); }

TEST(FieldSubdivision, SplitsAtTheMeanAlongTheLargestVarianceAxis) {
    const PositionBounds scene = box(glm::vec3(0.0f), glm::vec3(4.0f, 1.0f, 1.0f));
    FieldConfig config = smallConfig(1000);
    Field field(scene, config);
    const auto samples =
        field_test::withPositiveRadiance(generateSyntheticSamples(twoLobeTarget(), scene, 1200, 5));
    field.addSamples(samples);
    const FieldUpdateReport report = field.update();

    // Every sample has non-zero radiance: 1200 >= 1000, so the root splits once (the children
    // get ~600 each, below the threshold).
    EXPECT_EQ(report.regionsSplit, 1u);
    ASSERT_EQ(field.regions().size(), 2u);
    const KdNode& root = field.tree().nodes()[0];
    ASSERT_FALSE(root.isLeaf());
    EXPECT_EQ(root.axis, 0u);  // x spans 4 units, y and z 1
    double meanX = 0.0;
    for (const auto& s : samples) meanX += s.position.x;
    meanX /= samples.size();
    EXPECT_EQ(root.splitPosition, static_cast<float>(meanX));
    EXPECT_NEAR(root.splitPosition, 2.0f, 0.15f);
    // The cells follow the plane; each child saw exactly its side of the batch.
    uint64_t leftCount = 0;
    for (const auto& s : samples) leftCount += s.position.x < root.splitPosition;
    EXPECT_EQ(field.regions()[0].positions.count(), leftCount);
    EXPECT_EQ(field.regions()[1].positions.count(), samples.size() - leftCount);
    EXPECT_EQ(field.regions()[0].cell.upper.x, root.splitPosition);
    EXPECT_EQ(field.regions()[1].cell.lower.x, root.splitPosition);
}

TEST(FieldSubdivision, ThresholdCountsOnlyNonZeroSamplesAcrossUpdates) {
    const PositionBounds scene = field_test::unitBox();
    Field field(scene, smallConfig(1000));
    auto samples =
        field_test::withPositiveRadiance(generateSyntheticSamples(twoLobeTarget(), scene, 6000, 9));
    for (size_t i = 999; i < samples.size(); ++i) samples[i].radiance = 0.0f;  // 999 non-zero
    field.addSamples(samples);
    EXPECT_EQ(field.update().regionsSplit, 0u);
    EXPECT_EQ(field.regions()[0].nonZeroSampleCount, 999u);
    EXPECT_EQ(field.regions()[0].positions.count(), 6000u);

    field.addSamples(field_test::withPositiveRadiance(
        generateSyntheticSamples(twoLobeTarget(), scene, 1, 10)));  // the 1000th
    EXPECT_EQ(field.update().regionsSplit, 1u);
    EXPECT_EQ(field.regions().size(), 2u);
}

TEST(FieldSubdivision, LargeBatchSubdividesRecursivelyBelowTheThreshold) {
    const PositionBounds scene = field_test::unitBox();
    Field field(scene, smallConfig(1000));
    field.addSamples(
        field_test::withPositiveRadiance(generateSyntheticSamples(twoLobeTarget(), scene, 12000, 11)));
    const FieldUpdateReport report = field.update();
    EXPECT_GE(report.regionsSplit, 11u);
    EXPECT_EQ(field.regions().size(), report.regionsSplit + 1u);
    EXPECT_EQ(field.tree().leafCount(), field.regions().size());
    uint64_t total = 0;
    for (const FieldRegion& region : field.regions()) {
        EXPECT_LT(region.nonZeroSampleCount, 1000u);
        EXPECT_GT(region.nonZeroSampleCount, 0u);
        total += region.positions.count();
        // Every sample seen by a region lies in its cell.
        EXPECT_GE(region.positions.bounds().lower.x, region.cell.lower.x);
        EXPECT_LE(region.positions.bounds().upper.x, region.cell.upper.x);
    }
    EXPECT_EQ(total, 12000u);
}

TEST(FieldSubdivision, UnsplittableDataStopsWithoutHanging) {
    const PositionBounds scene = field_test::unitBox();
    Field field(scene, smallConfig(100));
    auto samples = generateSyntheticSamples(twoLobeTarget(), scene, 3000, 12);
    for (auto& s : samples) s.position = glm::vec3(0.25f, 0.5f, 0.75f);
    field.addSamples(samples);
    EXPECT_EQ(field.update().regionsSplit, 0u);
    EXPECT_EQ(field.regions().size(), 1u);
}

// Scene coordinates around 1e6 with a region one unit wide (float spacing 1/16 there): the
// tree splits inside the sample range, every region stays consistent and queries stay finite.
TEST(FieldSubdivision, WorksAtLargeCoordinatesWithTinyRegions) {
    const glm::vec3 origin(1.0e6f, -1.0e6f, 2.0e6f);
    const PositionBounds scene = box(origin, origin + glm::vec3(1.0f));
    const SyntheticTarget target = makeMultiLobeTarget(3, origin + glm::vec3(0.5f), 0.0f, 5);
    Field field(scene, smallConfig(500));
    field.addSamples(
        field_test::withPositiveRadiance(generateSyntheticSamples(target, scene, 3000, 15)));
    const FieldUpdateReport report = field.update();
    EXPECT_GE(report.regionsSplit, 3u);
    for (const KdNode& node : field.tree().nodes()) {
        if (node.isLeaf()) continue;
        EXPECT_GT(node.splitPosition, scene.lower[node.axis]);
        EXPECT_LT(node.splitPosition, scene.upper[node.axis]);
    }
    for (const FieldRegion& region : field.regions()) {
        EXPECT_TRUE(region.fit.valid);
        for (int axis = 0; axis < 3; ++axis) {
            EXPECT_GE(region.positions.variance()[axis], 0.0);
            EXPECT_LT(region.positions.variance()[axis], 1.0);
        }
        const glm::vec3 query = glm::vec3(region.positions.mean());
        const VMFMixture expected = target.mixtureAt(query);
        const glm::vec3 firstLobe(expected.meanX[0], expected.meanY[0], expected.meanZ[0]);
        const float pdf = field.pdf(query, firstLobe);  // pdf towards an emitter
        EXPECT_TRUE(std::isfinite(pdf));
        EXPECT_GT(pdf, 0.0f);
    }
}

// Samples outside the scene bounds are kept (they go to the boundary leaves) and the cells stay
// valid boxes even when a split plane falls outside the scene.
TEST(FieldSubdivision, SamplesOutsideTheSceneBoundsAreHandled) {
    const PositionBounds scene = field_test::unitBox();
    Field field(scene, smallConfig(500));
    const PositionBounds outside = box(glm::vec3(3.0f, 0.0f, 0.0f), glm::vec3(4.0f, 1.0f, 1.0f));
    const SyntheticTarget target = twoLobeTarget();
    field.addSamples(field_test::withPositiveRadiance(generateSyntheticSamples(target, outside, 2000, 16)));
    EXPECT_GE(field.update().regionsSplit, 1u);
    for (const FieldRegion& region : field.regions()) {
        for (int axis = 0; axis < 3; ++axis) EXPECT_LE(region.cell.lower[axis], region.cell.upper[axis]);
    }
    GuidingDistribution distribution;
    EXPECT_TRUE(field.findDistribution(glm::vec3(3.5f, 0.5f, 0.5f), distribution));
}

// Children inherit the parent's mixture with statistics decayed by alpha = 0.25 (Eq. 30): a
// child that receives no sample in the splitting iteration keeps exactly that inheritance.
TEST(FieldSubdivision, ChildrenInheritDecayedParentStatistics) {
    const PositionBounds scene = box(glm::vec3(0.0f), glm::vec3(4.0f, 1.0f, 1.0f));
    FieldConfig config = smallConfig(2000);
    config.spatialSplatting = false;
    Field field(scene, config);
    field.addSamples(
        field_test::withPositiveRadiance(generateSyntheticSamples(twoLobeTarget(), scene, 1200, 13)));
    field.update();
    ASSERT_EQ(field.regions().size(), 1u);
    const RegionFitState parent = field.regions()[0].fit;
    ASSERT_TRUE(parent.valid);

    // 900 more samples, all in x < 1: the total passes 2000, the split lies near x = 1.36.
    field.addSamples(field_test::withPositiveRadiance(generateSyntheticSamples(
        twoLobeTarget(), box(glm::vec3(0.0f), glm::vec3(1.0f)), 900, 14)));
    field.update();
    ASSERT_EQ(field.regions().size(), 2u);
    ASSERT_GT(field.tree().nodes()[0].splitPosition, 1.0f);
    const RegionFitState& right = field.regions()[1].fit;
    EXPECT_EQ(field.regions()[1].positions.count(), 0u);
    EXPECT_DOUBLE_EQ(totalWeight(right.statistics),
                     config.fit.subdivisionDecay * totalWeight(parent.statistics));
    EXPECT_EQ(right.sampleCount, parent.sampleCount);  // N of the priors is not decayed (Sec. 5)
    EXPECT_EQ(right.referencePoint, parent.referencePoint);
    ASSERT_EQ(right.mixture.lobeCount, parent.mixture.lobeCount);
    for (int k = 0; k < parent.mixture.lobeCount; ++k) {
        EXPECT_EQ(right.mixture.weight[k], parent.mixture.weight[k]);
        EXPECT_EQ(right.mixture.kappa[k], parent.mixture.kappa[k]);
    }
    // The left child moved its reference point to the mean of its samples.
    EXPECT_NEAR(field.regions()[0].fit.referencePoint.x, 0.5f, 0.1f);
}

}  // namespace
}  // namespace guiding
