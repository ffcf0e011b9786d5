<PHONEME time="0.5" textgrid="../../../examples/recorded/hello.TextGrid" tier="phone"/>
