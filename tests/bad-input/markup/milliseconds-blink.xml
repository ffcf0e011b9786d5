<BLINK time="1" duration="300"/>
