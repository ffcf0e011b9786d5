<BLINK time="1" duration="5000"/>
