// The registry template: names to factories, one message for an unknown name with the
// nearest known one, and duplicates refused.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "support/registry.hpp"

using namespace bearingsim::support;

namespace {
struct Shape {
  virtual ~Shape() = default;
  virtual double area() const = 0;
};
struct Square final : Shape {
  explicit Square(double edge) : side(edge) {}
  double area() const override { return side * side; }
  double side;
};
using ShapeRegistry = Registry<Shape, double>;
}  // namespace

TEST(EditDistance, ClassicPairs) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // two substitutions, one insertion
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
}

TEST(NearestName, ATypoIsNamedAFarNameIsNot) {
  const std::vector<std::string> known = {"native", "ngspice", "ngspice-batch"};
  EXPECT_EQ(nearest_name("nativ", known), "native");
  EXPECT_EQ(nearest_name("ngspice_batch", known), "ngspice-batch");
  EXPECT_EQ(nearest_name("spectre", known), "");
  EXPECT_EQ(nearest_name("rn", {"run", "static", "sweep"}), "run");
}

TEST(Registry, MakesByNameWithTheFactorysArguments) {
  ShapeRegistry shapes("shape", {{"square", [](double s) { return std::make_unique<Square>(s); }}});
  EXPECT_DOUBLE_EQ(shapes.make("square", 3.0)->area(), 9.0);
  EXPECT_TRUE(shapes.contains("square"));
  EXPECT_FALSE(shapes.contains("circle"));
}

TEST(Registry, UnknownNamesGetTheOneMessage) {
  ShapeRegistry shapes("shape");
  shapes.add("square", [](double s) { return std::make_unique<Square>(s); });
  shapes.add("rectangle", [](double s) { return std::make_unique<Square>(s); });
  try {
    shapes.make("sqare", 1.0);
    ADD_FAILURE() << "no exception";
  } catch (const UnknownName& e) {
    EXPECT_STREQ(e.what(),
                 "unknown shape 'sqare' (known: rectangle, square; did you mean 'square'?)");
  }
  try {
    shapes.make("circle", 1.0);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {  // UnknownName is an invalid_argument
    EXPECT_STREQ(e.what(), "unknown shape 'circle' (known: rectangle, square)");
  }
}

TEST(Registry, DuplicatesAndEmptyEntriesAreRefused) {
  ShapeRegistry shapes("shape");
  auto square = [](double s) { return std::make_unique<Square>(s); };
  shapes.add("square", square);
  EXPECT_THROW(shapes.add("square", square), std::invalid_argument);
  EXPECT_THROW(shapes.add("", square), std::invalid_argument);
  EXPECT_THROW(shapes.add("empty", ShapeRegistry::Factory{}), std::invalid_argument);
  EXPECT_EQ(shapes.names(), (std::vector<std::string>{"square"}));
}
