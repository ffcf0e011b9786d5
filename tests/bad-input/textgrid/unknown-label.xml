<PHONEME time="0.5" textgrid="unknown-label.TextGrid"/>
