<additional>
<vType id="a" length="4"><param key="btw.model" value="mass3"/></vType>
<vType id="b" maxSpeed="x"/>
</additional>
