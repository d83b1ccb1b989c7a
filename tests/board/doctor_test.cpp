// lazo doctor's judgements on synthetic pulses: closed-form responses of RC ladders (and of the
// miswired circuits) computed here from their transfer functions, sampled at 10 Hz, with ADC
// noise, the ADC's steps and the telemetry's 10 mV.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "host/board/doctor_analysis.hpp"

namespace doctor = lazo::board::doctor;
using lazo::plant::RcLadder;

namespace {

constexpr double kTs = 0.1;

// The unit step response at t of H(s) = (z s + 1) / (a s^2 + b s + 1) (two real poles), by its
// partial fractions: 1 + sum over the poles p of (z p + 1) / (a p (p - q)) e^{p t}.
double secondOrderStep(double a, double b, double z, double t) {
  if (t <= 0) return 0;
  const double d = std::sqrt(b * b - 4 * a);
  const double p1 = (-b + d) / (2 * a), p2 = (-b - d) / (2 * a);
  return 1 + (z * p1 + 1) / (a * p1 * (p1 - p2)) * std::exp(p1 * t) +
         (z * p2 + 1) / (a * p2 * (p2 - p1)) * std::exp(p2 * t);
}

struct Circuit {
  std::function<double(double)> step;  // unit step response
};

Circuit ladder(const RcLadder& l, bool onC1 = false) {
  const double a = l.r1 * l.r2 * l.c1 * l.c2, b = l.r1 * l.c1 + l.r1 * l.c2 + l.r2 * l.c2;
  const double z = onC1 ? l.r2 * l.c2 : 0;
  return {[=](double t) { return secondOrderStep(a, b, z, t); }};
}

Circuit firstOrder(double tau, double gain = 1) {
  return {[=](double t) { return t <= 0 ? 0 : gain * (1 - std::exp(-t / tau)); }};
}

// The pulse as the doctor records it: u0 held from 3 s before the record begins (the plant not
// at rest: before that it rested at 0 V), 20 samples, then u1 for 70; y read at each sample
// before that sample's output as the firmware reads it (the mean of 4 conversions, each with
// Gaussian noise of noiseLsb rms, rounded to ADC steps), in the telemetry's 10 mV.
doctor::Pulse recordPulse(const Circuit& c, double u0, double u1, double noiseLsb, unsigned seed,
                          double scale = 1, bool rounded = true) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> noise(0, noiseLsb);
  doctor::Pulse p;
  for (int k = 0; k < 90; ++k) {
    const double t = k * kTs, tStep = 20 * kTs;
    const double y = scale * (u0 * c.step(t + 3) + (u1 - u0) * c.step(t - tStep + 1e-12));
    // The firmware's y: the rounded mean of 4 conversions, each with its noise.
    double sum = 0;
    for (int c = 0; c < 4; ++c) {
      sum += std::min(1023.0, std::max(0.0, std::round(y / doctor::kLsb + noise(gen))));
    }
    const double counts = std::round(sum / 4);
    p.y.push_back(rounded ? std::round(counts * doctor::kLsb * 100) / 100 : y);
    p.u.push_back(k < 20 ? u0 : u1);
  }
  return p;
}

const doctor::Finding& plantFinding(const doctor::PlantAnalysis& a) {
  EXPECT_EQ(a.findings.size(), 1u);
  return a.findings.front();
}

}  // namespace

// All well on the lab's parts and two other ladders, with 0 and 2 LSB of noise and from several
// noise draws: gain within 0.05 of 1, the time constants those of the two poles of the
// ladder's denominator within 15 % (the slow one) and 40 % (the fast one, seen through the slow
// one's 5.8 s on the third ladder), for the telemetry's 10 mV and the noise (on exact samples
// the search is within 1 %, below); the noise estimate within 0.5 LSB of y's (half the
// conversions' noise: the mean of 4; the telemetry's 10 mV add 0.6 LSB rms).
TEST(Doctor, AllWellOnLadders) {
  const RcLadder ladders[] = {RcLadder{}, RcLadder{4700, 10000, 220e-6, 100e-6},
                              RcLadder{22000, 22000, 100e-6, 100e-6}};
  for (const RcLadder& l : ladders) {
    const double a = l.r1 * l.r2 * l.c1 * l.c2, b = l.r1 * l.c1 + l.r1 * l.c2 + l.r2 * l.c2;
    const double d = std::sqrt(b * b - 4 * a);
    const double slow = (b + d) / 2, fast = (b - d) / 2;  // time constants, s
    for (double noise : {0.0, 2.0}) {
      for (unsigned seed = 1; seed <= 5; ++seed) {
        const auto an = doctor::analysePulse(recordPulse(ladder(l), 2.51, 3.51, noise, seed), l);
        const auto& f = plantFinding(an);
        SCOPED_TRACE("R1 " + std::to_string(l.r1) + " noise " + std::to_string(noise));
        EXPECT_EQ(f.level, doctor::Level::kOk) << f.text;
        EXPECT_NEAR(an.two.k, 1, 0.05);
        EXPECT_NEAR(an.two.t1 / slow, 1, 0.15) << an.two.t1 << " vs " << slow;
        EXPECT_NEAR(an.two.t2 / fast, 1, 0.4) << an.two.t2 << " vs " << fast;
        EXPECT_FALSE(an.singleTimeConstant);
        EXPECT_NEAR(an.noiseLsb, std::sqrt(noise * noise / 4 + 0.35), 0.5);
      }
    }
  }
  // Downwards from near the top, as the doctor steps when u + 1 V would pass 4 V.
  const auto an =
      doctor::analysePulse(recordPulse(ladder(RcLadder{}), 4.31, 3.31, 2, 7), RcLadder{});
  EXPECT_EQ(plantFinding(an).level, doctor::Level::kOk) << plantFinding(an).text;
}

// Exact samples of a ladder give its time constants and gain to 1 % (the search's step).
TEST(Doctor, FitIsExactOnExactSamples) {
  const RcLadder l{22000, 22000, 100e-6, 100e-6};
  const double a = l.r1 * l.r2 * l.c1 * l.c2, b = l.r1 * l.c1 + l.r1 * l.c2 + l.r2 * l.c2;
  const double d = std::sqrt(b * b - 4 * a);
  const auto fit = doctor::fitPulse(recordPulse(ladder(l), 2.51, 3.51, 0, 1, 1, false), 2, false);
  EXPECT_NEAR(fit.k, 1, 0.01);
  EXPECT_NEAR(fit.t1 / ((b + d) / 2), 1, 0.01);
  EXPECT_NEAR(fit.t2 / ((b - d) / 2), 1, 0.01);
  EXPECT_LT(fit.rms, 1e-4);
}

// Each miswiring named: A2 on the C1 node (a zero: a jump), C2 missing (one time constant
// R1 C1), C1 missing (one time constant (R1 + R2) C2), a load (gain 0.5), A2 or the PWM off
// the circuit (no motion).
TEST(Doctor, NamesEachMiswiring) {
  const RcLadder lab;
  // The finding of the first of five noise draws, each of which must say the same.
  const auto text = [&](const Circuit& c, double scale = 1) {
    std::string first;
    for (unsigned seed = 11; seed < 16; ++seed) {
      const auto an = doctor::analysePulse(recordPulse(c, 2.51, 3.51, 2, seed, scale), lab);
      const auto& f = plantFinding(an);
      EXPECT_EQ(f.level, doctor::Level::kProblem) << f.text;
      if (first.empty()) first = f.text;
      EXPECT_EQ(f.text.substr(0, 8), first.substr(0, 8)) << f.text;
    }
    std::printf("[ doctor ] %s\n", first.c_str());
    return first;
  };
  EXPECT_NE(text(ladder(lab, true)).find("A2 is on the R1/C1 node"), std::string::npos);
  EXPECT_NE(text(firstOrder(lab.r1 * lab.c1)).find("C2 is missing"), std::string::npos);
  EXPECT_NE(text(firstOrder((lab.r1 + lab.r2) * lab.c2)).find("C1 is missing"), std::string::npos);
  EXPECT_NE(text(ladder(lab), 0.5).find("the DC gain is 0.50"), std::string::npos);
  EXPECT_NE(text(firstOrder(1, 0)).find("A2 does not follow the output"), std::string::npos);
  // An open input that reads anything between 0 and 5 V.
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> anything(0, 5);
  doctor::Pulse open = recordPulse(ladder(lab), 2.51, 3.51, 0, 1);
  for (double& y : open.y) y = std::round(anything(gen) * 100) / 100;
  const auto an = doctor::analysePulse(open, lab);
  EXPECT_NE(plantFinding(an).text.find("A2 does not follow the output"), std::string::npos)
      << plantFinding(an).text;
  // An open input whose sample-and-hold wanders: a random walk of 0.2 V a sample, in 0..5 V.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 walk(seed);
    std::normal_distribution<double> step(0, 0.2);
    double v = 2;
    for (double& y : open.y) {
      v = std::min(5.0, std::max(0.0, v + step(walk)));
      y = std::round(v * 100) / 100;
    }
    const auto w = doctor::analysePulse(open, lab);
    EXPECT_NE(plantFinding(w).text.find("A2 does not follow the output"), std::string::npos)
        << seed << ": " << plantFinding(w).text;
  }
}

TEST(Doctor, VccNoiseAndSwitch) {
  EXPECT_EQ(doctor::vccFinding("4.98").level, doctor::Level::kOk);
  EXPECT_EQ(doctor::vccFinding("4.75").level, doctor::Level::kOk);
  EXPECT_EQ(doctor::vccFinding("5.25").level, doctor::Level::kOk);
  EXPECT_EQ(doctor::vccFinding("5.26").level, doctor::Level::kOk);  // one bandgap code: 0.025 V
  EXPECT_EQ(doctor::vccFinding("4.74").level, doctor::Level::kOk);
  EXPECT_EQ(doctor::vccFinding("4.70").level, doctor::Level::kProblem);
  EXPECT_EQ(doctor::vccFinding("5.29").level, doctor::Level::kProblem);
  EXPECT_NE(doctor::vccFinding("5.30").text.find("outside USB's 4.75..5.25 V (measured to 0.02 V)"),
            std::string::npos);
  EXPECT_EQ(doctor::vccFinding("").level, doctor::Level::kNote);
  EXPECT_NE(doctor::vccFinding("").text.find("too old"), std::string::npos);
  EXPECT_EQ(doctor::vccFinding("x").level, doctor::Level::kProblem);
  // A drift is not noise: a ramp has none; +-4 LSB alternating has 4 rms.
  std::vector<double> ramp, square;
  for (int i = 0; i < 20; ++i) {
    ramp.push_back(1 + 0.01 * i);
    square.push_back(2 + (i % 2 ? 4 : -4) * doctor::kLsb);
  }
  EXPECT_NEAR(doctor::detrendedRmsLsb(ramp), 0, 1e-9);
  EXPECT_NEAR(doctor::detrendedRmsLsb(square), 4, 0.25);
  EXPECT_EQ(doctor::noiseFinding("A1", 2.9).level, doctor::Level::kOk);
  EXPECT_NE(doctor::noiseFinding("A1", 3.5).text.find("potentiometer"), std::string::npos);
  EXPECT_EQ(doctor::noiseFinding("A2", 3.5).level, doctor::Level::kProblem);
  EXPECT_EQ(doctor::switchFinding({"square", "square", "square"}).level, doctor::Level::kOk);
  EXPECT_NE(doctor::switchFinding({"pot", "pot"}).text.find("reads high"), std::string::npos);
  EXPECT_NE(doctor::switchFinding({"square", "square", "pot"}).text.find("floating"),
            std::string::npos);
}
