// The error corpus (tests/interop/errors/): malformed or unsupported .fis, .fll and .fcl files,
// each with the exact message and position flcgen gives, through the API and through
// `flcgen import` (exit 2, no spec written).
#include <gtest/gtest.h>

#include <filesystem>

#include "interop/interop.hpp"
#include "unit/test_files.hpp"

namespace flcgen {
namespace {

struct ErrorCase {
  const char* file;  // in tests/interop/errors
  int line, column;
  const char* message;
};

const ErrorCase kCases[] = {
    {"fcl_bounded_sum.fcl", 39, 12,
     "ACCU : BSUM is not supported (BSUM bounds and NSUM normalises the sum); expected MAX or UnboundedSum"},
    {"fcl_default_nc.fcl", 31, 16,
     "DEFAULT := NC (keep the last output when no rule fires) is not supported; expected a number"},
    {"fcl_mixed_connectives.fcl", 40, 51,
     "rule mixes AND and OR; flcgen rules join their tests with one connective"},
    {"fcl_not.fcl", 41, 28,
     "negation (NOT) is not supported; expected a term of input 'service'"},
    {"fcl_point_list_not_a_shape.fcl", 28, 21,
     "term 'average': the points (10, 0) (15, 0.5) (20, 0) are not a triangle, trapezoid or shoulder; expected degrees 0 1 0, 0 1 1 0, 1 0 or 0 1"},
    {"fcl_rule_weight.fcl", 41, 58,
     "rule weight 0.8 is not supported; expected 1 (or no WITH)"},
    {"fcl_unclosed_comment.fcl", 12, 1,
     "unclosed comment; expected '*)' before the end of the file"},
    {"fcl_unknown_term.fcl", 41, 28,
     "unknown term 'fine' of input 'service'; expected one of poor, good, excellent"},
    {"fis_and_method.fis", 8, 11,
     "AndMethod='einstein_product' is not supported; expected one of min, prod"},
    {"fis_hedge_index.fis", 36, 1,
     "antecedent of input 'service' 1.2: a fractional index is a hedge (very, somewhat, ...) to the fuzzy-logic toolkit; hedges are not supported; expected a whole term index"},
    {"fis_mf_index_overflow.fis", 26, 1, "MF99999999999: index 99999999999 is too large; expected at most 1000000"},
    {"fis_names_collide.fis", 19, 5,
     "MF2 'poor_1' of input 'service' is 'poor_1' as a flcgen name, as is an earlier term's; expected distinct names"},
    {"fis_negated_antecedent.fis", 37, 1,
     "antecedent of input 'service' -2: negation (NOT) is not supported; expected a term index from 0 to 2"},
    {"fis_num_rules.fis", 7, 10,
     "NumRules=3 but [Rules] has 2 rules; expected NumRules=2"},
    {"fis_or_connection.fis", 37, 14,
     "rule connection 3 is not supported; expected 1 (AND) or 2 (OR)"},
    {"fis_rule_weight.fis", 37, 9,
     "rule weight 0.5 is not supported; expected 1"},
    {"fis_section_index_overflow.fis", 21, 2,
     "section [Input99999999999]: index 99999999999 is too large; expected at most 1000000"},
    {"fis_sugeno_max_aggregation.fis", 11, 11,
     "AggMethod='max' in a Sugeno system merges rules with the same output by max, and flcgen sums every rule's weight; expected 'sum'"},
    {"fis_two_outputs.fis", 6, 12,
     "NumOutputs=2: flcgen controllers have exactly one output; expected 1"},
    {"fis_unknown_mf.fis", 26, 13,
     "MF2 'tasty' of input 'food': membership function 'cosmf' is not supported; expected one of trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, zmf, smf, pimf"},
    {"fis_wrong_parameter_count.fis", 19, 20,
     "MF2 'good' of input 'service': trimf takes 3 parameters, got 2"},
    {"fll_activation.fll", 30, 15,
     "activation 'Highest' is not supported; expected General"},
    {"fll_default_nan.fll", 21, 12,
     "default: 'nan' is not supported; expected a number (the output when no rule fires)"},
    {"fll_discrete_term.fll", 14, 15,
     "term 'tasty': fuzzylite's Discrete term is not supported; expected one of Triangle, Trapezoid, Ramp, Rectangle, Gaussian, GaussianProduct, Bell, Sigmoid, SigmoidDifference, SigmoidProduct, ZShape, SShape, PiShape, Constant, Linear"},
    {"fll_hedge.fll", 31, 23,
     "hedge 'very' is not supported; expected a term of input 'service'"},
    {"fll_mixed_connectives.fll", 31, 47,
     "rule mixes 'and' and 'or'; flcgen rules join their tests with one connective"},
    {"fll_parentheses.fll", 31, 12,
     "parentheses in rules are not supported; expected 'input is term'"},
    {"fll_rule_weight.fll", 32, 71,
     "rule weight 0.5 is not supported; expected 1 (or no 'with')"},
    {"fll_term_height.fll", 8, 30,
     "term 'good': height 0.8 is not supported; expected 1 (or none)"},
    {"fll_two_outputs.fll", 25, 1,
     "a second OutputVariable; flcgen controllers have exactly one output"},
};

std::string corpus_path(const char* file) { return std::string(FLCGEN_SOURCE_DIR) + "/tests/interop/errors/" + file; }

TEST(InteropErrors, CorpusCoversEveryFormat) {
  int fis = 0, fll = 0, fcl = 0;
  for (const ErrorCase& c : kCases) {
    const std::string name = c.file;
    (name.ends_with(".fis") ? fis : name.ends_with(".fll") ? fll : fcl)++;
  }
  EXPECT_GE(fis, 5);
  EXPECT_GE(fll, 5);
  EXPECT_GE(fcl, 5);
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(FLCGEN_SOURCE_DIR) + "/tests/interop/errors"))
    files += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, std::size(kCases)) << "every file of the corpus has a row here";
}

TEST(InteropErrors, EachFileGivesItsMessageAndPosition) {
  for (const ErrorCase& c : kCases) {
    SCOPED_TRACE(c.file);
    const std::string path = corpus_path(c.file);
    try {
      interop::import_file(path);
      ADD_FAILURE() << "imported without an error";
    } catch (const SpecError& e) {
      EXPECT_EQ(e.where().file, path);
      EXPECT_EQ(e.where().line, c.line);
      EXPECT_EQ(e.where().column, c.column);
      EXPECT_EQ(e.message(), c.message);
    }
  }
}

TEST(InteropErrors, ImportCommandExitsTwoAndWritesNothing) {
  for (const ErrorCase& c : kCases) {
    SCOPED_TRACE(c.file);
    test_support::TempDir dir;
    const test_support::FlcgenRun run = test_support::run_flcgen(dir, "import '" + corpus_path(c.file) + "' -o spec.yaml");
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(run.err, corpus_path(c.file) + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": " +
                           c.message + "\n");
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {  // no spec, no temporary file
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(name == "stdout.txt" || name == "stderr.txt") << name;
    }
  }
}

}  // namespace
}  // namespace flcgen
