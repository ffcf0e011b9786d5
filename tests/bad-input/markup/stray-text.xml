Hello, I am the face.
<BLINK time="0.5"/>
