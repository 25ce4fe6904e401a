// Tests of the Plc model (include/delmesh/surface/plc.hpp).

#include "delmesh/surface/plc.hpp"

#include <gtest/gtest.h>

using delmesh::Plc;

TEST(Plc, BuildersKeepOffsetsConsistent) {
  Plc plc;
  for (int i = 0; i < 4; ++i) plc.add_point(i, i * i, 0);
  plc.add_triangle(0, 1, 2, 5);
  plc.begin_facet(7);
  plc.add_polygon({0, 1, 2, 3});
  plc.add_polygon({1, 3});
  plc.add_facet_hole(0.5, 0.5, 0);
  plc.validate_indices();
  EXPECT_EQ(plc.num_points(), 4u);
  EXPECT_EQ(plc.num_facets(), 2u);
  EXPECT_EQ(plc.num_polygons(), 3u);
  EXPECT_EQ(plc.facet_num_polygons(1), 2u);
  EXPECT_EQ(plc.facet_first_polygon(1), 1u);
  EXPECT_EQ(plc.polygon(2).size(), 2u);
  EXPECT_EQ(plc.facet_num_holes(0), 0u);
  EXPECT_EQ(plc.facet_num_holes(1), 1u);
  EXPECT_EQ(plc.facet_hole(1, 0)[1], 0.5);
  EXPECT_EQ(plc.facet_markers[1], 7);
}

TEST(Plc, ValidateIndicesNamesTheProblem) {
  Plc plc;
  plc.add_point(0, 0, 0);
  plc.add_triangle(0, 0, 3);
  try {
    plc.validate_indices();
    FAIL() << "no exception";
  } catch (const delmesh::Error& e) {
    EXPECT_NE(std::string(e.what()).find("polygon 0 uses vertex 3 of 1"), std::string::npos)
        << e.what();
  }
  Plc bad;
  bad.points = {0, 0};
  EXPECT_THROW(bad.validate_indices(), delmesh::Error);
  Plc bad2;
  bad2.add_point(0, 0, 0);
  bad2.point_markers = {1, 2};
  EXPECT_THROW(bad2.validate_indices(), delmesh::Error);
}

TEST(Plc, RegionIdAndAppend) {
  EXPECT_EQ(delmesh::region_id_from_attribute(3.0, 1), 3);
  EXPECT_EQ(delmesh::region_id_from_attribute(-2.0, 1), -2);
  EXPECT_EQ(delmesh::region_id_from_attribute(2.5, 4), 4);
  Plc a, b;
  a.add_point(0, 0, 0), a.add_point(1, 0, 0), a.add_point(0, 1, 0);
  a.add_triangle(0, 1, 2, 1);
  b.add_point(0, 0, 1), b.add_point(1, 0, 1), b.add_point(0, 1, 1);
  b.begin_facet(2);
  b.add_polygon({0, 1, 2});
  b.add_facet_hole(0.1, 0.1, 1);
  b.holes = {5, 5, 5};
  b.regions.push_back({{0, 0, 0}, 4, 4, -1});
  b.point_markers = {9, 9, 9};
  delmesh::append_plc(a, b, 10);
  a.validate_indices();
  EXPECT_EQ(a.num_points(), 6u);
  EXPECT_EQ(a.num_facets(), 2u);
  EXPECT_EQ(a.polygon(1)[0], 3u);
  EXPECT_EQ(a.facet_markers[1], 12);
  EXPECT_EQ(a.facet_num_holes(1), 1u);
  EXPECT_EQ(a.point_markers[0], 0);
  EXPECT_EQ(a.point_markers[5], 9);
  EXPECT_EQ(a.num_holes(), 1u);
  EXPECT_EQ(a.regions.size(), 1u);
}
