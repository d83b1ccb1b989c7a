// A student's sketch, timed as many are: the PI of the lab (K = 1.5996, z0 = 0.9594) once per
// loop, then delay(100). The period is 100 ms plus the loop's own work (two conversions, the float
// arithmetic, the prints), so the samples drift off the 100-ms grid by that much every period.
const int kPwmPin = 6;
const int kOutputPin = A2;
const float kGain = 1.5996;
const float kZero = 0.9594;

float previousError = 0;
float previousU = 0;
unsigned long samples = 0;

void setup() {
  Serial.begin(9600);
  pinMode(7, INPUT);
}

void loop() {
  // The seed's square wave, counted in samples: 60 at 3.5 V, 60 at 1 V.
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
  delay(100);
}
