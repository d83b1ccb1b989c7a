// A student's sketch scheduled right: the same PI (K = 1.5996, z0 = 0.9594), started every 100 ms
// of millis() on a fixed schedule (the next start is the last one plus 100 ms, not now plus
// 100 ms), so the loop's own work does not add up. millis() counts Timer0 overflows of 1.024 ms
// with a fractional catch-up: each start lies within about a millisecond of the grid, no drift.
const int kPwmPin = 6;
const int kOutputPin = A2;
const float kGain = 1.5996;
const float kZero = 0.9594;
const unsigned long kPeriodMs = 100;

float previousError = 0;
float previousU = 0;
unsigned long samples = 0;
unsigned long nextStart = 0;

void setup() {
  Serial.begin(9600);
  pinMode(7, INPUT);
  nextStart = millis();
}

void loop() {
  if (long(millis() - nextStart) < 0) return;  // wraps after 49 days: compare the difference
  nextStart += kPeriodMs;
  const float r = (samples / 60) % 2 == 0 ? 3.5 : 1.0;
  const float y = analogRead(kOutputPin) * 5.0 / 1023.0;
  const float e = r - y;
  float u = previousU + kGain * e - kGain * kZero * previousError;
  previousError = e;
  previousU = u;
  u = constrain(u, 0.0, 5.0);
  analogWrite(kPwmPin, u * 255 / 5.0);
  Serial.print("r:");
  Serial.print(r);
  Serial.print("\ty:");
  Serial.print(y);
  Serial.print("\tu:");
  Serial.println(u);
  ++samples;
}
