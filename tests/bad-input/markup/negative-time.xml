<BLINK time="-0.5"/>
